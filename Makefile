# prism -- the two set-up commands are `make demo` and `make test`; both install what is
# missing first and are safe to run again.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: demo test build deps bench sanitize fuzz clean

demo: build
	./$(BUILD)/prism render -o prism.png
	@echo "prism: wrote prism.png"

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

deps:
	@scripts/install-deps.sh

build: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPRISM_WERROR=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer.
sanitize:
	@$(MAKE) --no-print-directory test BUILD=build-sanitize CMAKE_FLAGS="-DPRISM_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo"

# The side-by-side comparison (docs/PERFORMANCE.md): prism vs llvmpipe and Embree in one run,
# the table on stdout, the rows in $(BUILD)/bench/scenes.csv, the plots in docs/.
# BENCH_ARGS=--quick for a short run, --full for every scene x resolution x thread count.
BENCH_ARGS ?=
bench:
	@scripts/install-deps.sh --bench
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPRISM_BUILD_BENCH=ON >/dev/null
	@cmake --build $(BUILD) -j $(JOBS) --target prism_bench_scenes prism_bench_micro
	./$(BUILD)/bench/prism_bench_scenes $(BENCH_ARGS) --csv $(BUILD)/bench/scenes.csv
	/usr/bin/python3 bench/plot.py $(BUILD)/bench/scenes.csv docs

clean:
	rm -rf build build-sanitize
