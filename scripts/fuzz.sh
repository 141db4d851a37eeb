#!/bin/sh
# Runs every libFuzzer target (fuzz/, docs/reliability.md) for a set time: `make fuzz`.
#   scripts/fuzz.sh [BUILD_DIR]      FUZZ_SECONDS (default 60) per target, FUZZ_RUNS (optional:
#                                    stop a target after this many executions), FUZZ_JOBS
#                                    (default 1) parallel fuzzing processes per target,
#                                    FUZZ_TARGETS (default: all)
# Builds BUILD_DIR (default build-fuzz) with clang, coverage, AddressSanitizer and UBSan.
# Each target starts from its saved corpus fuzz/corpus/<target>/ (read only) and keeps what
# it finds in BUILD_DIR/corpus/<target>/; crashes, hangs and sanitizer reports are saved as
# BUILD_DIR/artifacts/<target>/crash-*, timeout-*, oom-* and make the script fail. The last
# lines are a table: executions, executions per second, coverage (edges) and findings.
set -eu
cd "$(dirname "$0")/.."
BUILD=${1:-build-fuzz}
SECONDS_PER_TARGET=${FUZZ_SECONDS:-60}
RUNS=${FUZZ_RUNS:--1}
JOBS=${FUZZ_JOBS:-1}
TARGETS=${FUZZ_TARGETS:-$(sed -n 's/^set(SWARMFORM_FUZZ_TARGETS \(.*\))$/\1/p' fuzz/CMakeLists.txt)}

# libFuzzer comes with Debian's clang (package clang, and libclang-rt-N-dev for its runtime).
probe=$(mktemp -d)
echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' >"$probe/p.cpp"
if ! clang++ -fsanitize=fuzzer "$probe/p.cpp" -o "$probe/p" >/dev/null 2>&1; then
  rm -rf "$probe"
  echo "fuzz: clang++ with libFuzzer is needed (apt-get install clang and libclang-rt-VERSION-dev)" >&2
  exit 2
fi
rm -rf "$probe"

if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS=-O1 \
    -DSWARMFORM_FUZZ=ON -DSWARMFORM_BUILD_TESTS=OFF -DSWARMFORM_BUILD_BENCH=OFF
fi
cmake --build "$BUILD" -j "$(nproc)" --target fuzz_targets

status=0
table=""
for t in $TARGETS; do
  mkdir -p "$BUILD/corpus/$t" "$BUILD/artifacts/$t"
  log="$BUILD/fuzz-$t.log"
  echo "fuzz: $t for ${SECONDS_PER_TARGET}s (log $log)"
  # -jobs N > 1 forks N fuzzing processes writing fuzz-<k>.log here; 1 runs in this process.
  parallel=""
  [ "$JOBS" -gt 1 ] && parallel="-jobs=$JOBS -workers=$JOBS"
  # shellcheck disable=SC2086
  if "$BUILD/fuzz/fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -runs="$RUNS" -max_len=4096 -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 $parallel \
       -artifact_prefix="$BUILD/artifacts/$t/" "$BUILD/corpus/$t" "fuzz/corpus/$t" >"$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  if [ "$JOBS" -gt 1 ]; then cat fuzz-*.log >>"$log" 2>/dev/null || true; rm -f fuzz-*.log; fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | awk '{s+=$1} END {print s+0}')
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | awk '{s+=$1} END {print s+0}')
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  findings=$(ls "$BUILD/artifacts/$t" | wc -l)
  table="$table$(printf '%-12s %12s execs %8s/s  cov %6s  findings %s  %s' "$t" "$execs" "$rate" "${cov:-?}" "$findings" "$result")
"
done
printf '\nfuzz results (%s s per target)\n%s' "$SECONDS_PER_TARGET" "$table"
exit $status
