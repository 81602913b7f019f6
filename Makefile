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

bench:
	@scripts/install-deps.sh --bench
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPRISM_BUILD_BENCH=ON >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)
	./$(BUILD)/bench/prism_bench_scenes

clean:
	rm -rf build build-sanitize
