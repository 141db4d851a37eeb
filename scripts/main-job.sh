#!/usr/bin/env bash
# The main job behind `make run`: every analysis swarmform has, on one pattern, with the
# results written under OUT. Steps that report a failed check (exit 1) do not stop the job.
set -euo pipefail
bin=${1:-build/swarmform}
pattern=${2:-patterns/triangle9.txt}
out=${3:-out}
threads=$(nproc)
mkdir -p "$out"

echo "== swarmform rules $pattern"
"$bin" rules "$pattern" --table-limit 20 | tee "$out/rules.txt"
"$bin" rules "$pattern" --format json > "$out/rules.json"
"$bin" rules "$pattern" --format swarmulator > "$out/rules-swarmulator.txt"

echo "== swarmform prove $pattern (every preset; witnesses in $out/prove-*.txt)"
for v in baseline alt1 alt2 alt3 alt4; do
  "$bin" prove "$pattern" --variant "$v" > "$out/prove-$v.txt" || true
  "$bin" prove "$pattern" --variant "$v" --format json > "$out/prove-$v.json" || true
done
"$bin" prove "$pattern" --weaker all --dot "$out/proof-dot" > "$out/prove-weaker.txt" || true

echo "== swarmform verify $pattern (every preset)"
for v in baseline alt1 alt2 alt3 alt4; do
  "$bin" verify "$pattern" --variant "$v" --threads "$threads" --unique-seconds 30 | tee "$out/verify-$v.txt" || true
  "$bin" verify "$pattern" --variant "$v" --threads "$threads" --unique-seconds 30 --format json > "$out/verify-$v.json" || true
done

echo "== swarmform unique $pattern (every preset)"
for v in baseline alt1 alt2 alt3 alt4; do
  "$bin" unique "$pattern" --variant "$v" --time-limit 30 -q | tee "$out/unique-$v.txt" || true
  "$bin" unique "$pattern" --variant "$v" --time-limit 30 -q --format json --max-listed 1000 > "$out/unique-$v.json" || true
done
"$bin" unique "$pattern" --matrices -q > "$out/unique-matrices.txt" || true

echo "== swarmform global $pattern (G_P, reachability, exact expected steps; every preset)"
"$bin" global "$pattern" --no-expected --threads "$threads" | tee "$out/global.txt" || true
for v in baseline alt1 alt2 alt3 alt4; do
  "$bin" global "$pattern" --variant "$v" --threads "$threads" --format json > "$out/global-$v.json" || true
done

echo "== swarmform grid $pattern (every preset, 100 trials each)"
for v in baseline alt1 alt2 alt3 alt4; do
  rm -rf "$out/grid-$v"
  "$bin" grid "$pattern" --variant "$v" --trials 100 --seed 1 --threads "$threads" \
      --max-steps 1000000 --quiet --out "$out/grid-$v" | tee "$out/grid-$v.txt"
done

echo "== swarmform sim $pattern (alt4 rules, 50 trials)"
rm -rf "$out/sim"
"$bin" sim "$pattern" --trials 50 --seed 1 --threads "$threads" --trace --quiet --out "$out/sim" | tee "$out/sim.txt"

echo "== swarmform report $pattern"
runs=()
for d in "$out"/grid-* "$out/sim"; do
  if [ -f "$d/manifest.json" ]; then runs+=(--run "$d"); fi
done
"$bin" report "$pattern" "${runs[@]}" --threads "$threads" --out "$out/report.html" > /dev/null
if [ -f "$out/sim/traces/trial-0.jsonl" ]; then
  "$bin" view "$out/sim/traces/trial-0.jsonl" --out "$out/sim-view.html" > /dev/null
fi

echo
echo "main job done: results in $out/"
echo "report: $out/report.html"
