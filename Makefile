# gapless — the two Quick start commands and a few helpers.
#   make demo    build the CLI; report, fill (makima, then auto), denoise and clean a clip the demo generates itself
#   make test    build and run every test, in release and under ASan/UBSan
#   make bench   build and run the benchmarks (Google Benchmark)
JOBS ?= 2
BUILD_PACKAGES := cmake make g++ libeigen3-dev libcli11-dev nlohmann-json3-dev
TEST_PACKAGES  := $(BUILD_PACKAGES) doctest-dev
BENCH_PACKAGES := $(BUILD_PACKAGES) libbenchmark-dev libboost-dev libgsl-dev
DEMO_DIR ?= demo-output

.PHONY: demo test test-release test-asan bench clean

demo:
	@.ci/ensure-packages $(BUILD_PACKAGES)
	cmake --preset release -DGAPLESS_BUILD_TESTS=OFF >/dev/null
	cmake --build --preset release -j$(JOBS) --target gapless-cli gapless-demo-clip
	@mkdir -p $(DEMO_DIR)
	build/release/examples/gapless-demo-clip $(DEMO_DIR)/raw.c3d
	build/release/examples/gapless info $(DEMO_DIR)/raw.c3d
	build/release/examples/gapless fill --method makima --max-gap 60 $(DEMO_DIR)/raw.c3d $(DEMO_DIR)/filled.c3d
	build/release/examples/gapless info $(DEMO_DIR)/filled.c3d
	build/release/examples/gapless filter --despike --lowpass 6 $(DEMO_DIR)/filled.c3d $(DEMO_DIR)/denoised.c3d
	build/release/examples/gapless fill --method auto --list $(DEMO_DIR)/raw.c3d $(DEMO_DIR)/auto.c3d
	build/release/examples/gapless clean $(DEMO_DIR)/raw.c3d $(DEMO_DIR)/clean.c3d

test: test-release test-asan

test-release:
	@.ci/ensure-packages $(TEST_PACKAGES)
	cmake --preset release -DGAPLESS_BUILD_TESTS=ON
	cmake --build --preset release -j$(JOBS)
	ctest --preset release -j$(JOBS)

test-asan:
	@.ci/ensure-packages $(TEST_PACKAGES)
	cmake --preset asan
	cmake --build --preset asan -j$(JOBS)
	ctest --preset asan -j$(JOBS)

bench:
	@.ci/ensure-packages $(BENCH_PACKAGES)
	cmake --preset bench
	cmake --build --preset bench -j$(JOBS)
	build/bench/bench/gapless-bench --benchmark_counters_tabular=true

clean:
	rm -rf build $(DEMO_DIR)
