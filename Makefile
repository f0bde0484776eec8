# gapless — the two Quick start commands and a few helpers.
#   make demo    build the CLI; synthesise takes, repair, segment, splice and compare them (gapless demo)
#   make test    build and run every test, in release and under ASan/UBSan
#   make bench   build and run the benchmarks (Google Benchmark)
JOBS ?= 2
BUILD_PACKAGES := cmake make g++ libeigen3-dev libcli11-dev nlohmann-json3-dev
TEST_PACKAGES  := $(BUILD_PACKAGES) doctest-dev chromium
BENCH_PACKAGES := $(BUILD_PACKAGES) libbenchmark-dev libboost-dev libgsl-dev
DEMO_DIR ?= demo-output

.PHONY: demo test test-release test-asan bench clean

demo:
	@.ci/ensure-packages $(BUILD_PACKAGES)
	cmake --preset release -DGAPLESS_BUILD_TESTS=OFF >/dev/null
	cmake --build --preset release -j$(JOBS) --target gapless-cli
	build/release/examples/gapless demo $(DEMO_DIR)

test: test-release test-asan

test-release:
	@.ci/ensure-packages $(TEST_PACKAGES)
	cmake --preset release -DGAPLESS_BUILD_TESTS=ON
	cmake --build --preset release -j$(JOBS)
	GAPLESS_REQUIRE_BROWSER=1 ctest --preset release -j$(JOBS)

test-asan:
	@.ci/ensure-packages $(TEST_PACKAGES)
	cmake --preset asan
	cmake --build --preset asan -j$(JOBS)
	GAPLESS_REQUIRE_BROWSER=1 ctest --preset asan -j$(JOBS)

bench:
	@.ci/ensure-packages $(BENCH_PACKAGES)
	cmake --preset bench
	cmake --build --preset bench -j$(JOBS)
	build/bench/bench/gapless-bench --benchmark_counters_tabular=true

clean:
	rm -rf build $(DEMO_DIR)
