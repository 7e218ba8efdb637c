# Thin wrapper: every target installs missing Debian packages first (scripts/setup), then uses CMake presets.
JOBS ?= $(shell nproc)
BUILD := build/release
SPH := $(BUILD)/bin/sph

.PHONY: all setup build verify verify-quick test test-asan bench format clean

all: build

setup:
	@bash scripts/setup

build: setup
	@cmake --preset release > /dev/null
	@cmake --build --preset release -j $(JOBS)

## make verify: the full verification suite (paper resolution); report in reports/latest/; JOBS cases at once, one
## thread each (same numbers as one at a time)
verify: build
	$(SPH) verify --tier full --report reports/latest --jobs $(JOBS)

## make verify-quick: the quick tier (what CI runs inside `make test`)
verify-quick: build
	$(SPH) verify --tier quick --report reports/latest --jobs $(JOBS)

## make test: unit tests and the quick verification tier through CTest
test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

## make test-asan: unit tests under AddressSanitizer + UndefinedBehaviorSanitizer
test-asan: setup
	@cmake --preset asan > /dev/null
	@cmake --build --preset asan -j $(JOBS)
	cd build/asan && ctest --output-on-failure -j $(JOBS) -L unit

## make bench: Google Benchmark suite; JSON in reports/bench/
bench: build
	@bash scripts/bench $(BUILD)

format:
	@find sph verification benchmarks -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	rm -rf build
