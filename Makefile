# Top-level entry points. `make run` and `make test` work on a fresh clone:
# they install what is missing, configure, build, then run.
BUILD ?= build
JOBS ?= $(shell nproc)
PATTERN ?= patterns/triangle9.txt
OUT ?= out

.PHONY: all deps configure build run test bench asan fuzz clean

all: build

deps:
	./scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

configure: deps $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The main job on the bundled default pattern.
run: build
	./scripts/main-job.sh $(BUILD)/swarmform $(PATTERN) $(OUT)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	for b in $(BUILD)/bench/bench_*; do $$b; done

# Debug build with AddressSanitizer and UBSan, then the whole suite.
asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSWARMFORM_SANITIZE=ON
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ctest --output-on-failure -j $(JOBS)

# Every fuzz target (clang, libFuzzer, ASan+UBSan) for FUZZ_SECONDS each (default 60);
# docs/reliability.md. `make test` replays the saved corpus without a fuzzer.
fuzz:
	SWARMFORM_EXTRA_PACKAGES=clang ./scripts/install-deps.sh
	./scripts/fuzz.sh build-fuzz

clean:
	rm -rf $(BUILD) build-asan build-fuzz
