# prism -- the two set-up commands are `make demo` and `make test`; both install what is
# missing first and are safe to run again.
#
# `make test` (what CI runs, .ci/run) is three steps; from a clean clone without ccache they
# took 1709 CPU-seconds, 14 min 47 s on 2 idle cores, before the unity build, the shared
# precompiled test header, Ninja and lld (docs/RELIABILITY.md, "How long make test takes"):
#   1. `make unit`: the release build (gcc -O3, -Werror) and its whole test suite (build/);
#   2. `make valgrind`: memcheck on the demo render at a small size (--error-exitcode=1);
#   3. `make sanitize`: the same suite again, built with clang under AddressSanitizer +
#      UndefinedBehaviorSanitizer (build-sanitize/), leak checking on (only Mesa's and LLVM's
#      own leaks suppressed: tests/sanitizer/lsan.supp), with a short libFuzzer run of every
#      parser (CTest label "fuzz").
# Not in `make test`: `make fuzz` (the long fuzzing run) and `make bench`.
BUILD ?= build
SANITIZE_BUILD ?= build-sanitize
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# Both builds are Ninja builds (a build folder made earlier by another generator keeps it), the
# library and the test programs compiled as unity builds, linked with lld: from a clean clone
# the two builds take about 45 % less CPU time (docs/RELIABILITY.md, "How long make test takes").
generator = $(if $(wildcard $(1)/CMakeCache.txt),,-G Ninja)
FAST_BUILD_FLAGS ?= -DPRISM_UNITY_BUILD=ON
FUZZ_SECONDS ?= 600

.PHONY: demo test unit build deps web bench bench-docs sanitize sanitize-build valgrind fuzz clean

# The demo builds the library and the tool only (not the test programs, the Python module, the
# web page or the MPI test tools: `make test` builds those), after installing only what they
# need (scripts/install-deps.sh --demo). A build folder that `make build` configured keeps its
# settings; a new one is configured without the tests and the Python module.
DEMO_CONFIG = $(if $(wildcard $(BUILD)/CMakeCache.txt),,-G Ninja -DPRISM_BUILD_TESTS=OFF -DPRISM_PYTHON=OFF)
demo:
	@scripts/install-deps.sh --demo
	@cmake -S . -B $(BUILD) $(DEMO_CONFIG) -DCMAKE_BUILD_TYPE=Release -DPRISM_WERROR=ON $(FAST_BUILD_FLAGS) $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS) --target prism
	./$(BUILD)/prism render -o prism.png
	@echo "prism: wrote prism.png"

test: unit valgrind sanitize

unit: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

deps:
	@scripts/install-deps.sh

# The learners' web page (docs/WEB.md): the library compiled to WebAssembly with emscripten
# and the static page, in web/dist (built in $(BUILD)/web). Serve it with
# `cd web/dist && python3 -m http.server` and open http://localhost:8000.
web: deps
	@JOBS=$(JOBS) scripts/web-build.sh $(BUILD)/web web/dist

# (The tests and the Python module are asked for by name: a folder `make demo` configured has
# them off.)
build: deps
	@cmake -S . -B $(BUILD) $(call generator,$(BUILD)) -DCMAKE_BUILD_TYPE=Release -DPRISM_WERROR=ON -DPRISM_BUILD_TESTS=ON -DPRISM_PYTHON=ON $(FAST_BUILD_FLAGS) $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j $(JOBS)

# clang, -O1 -g1: the cheapest build that keeps ASan's reports readable (file:line) while the
# suite still runs in a few minutes; the fuzz targets come from the same build (one compile of
# the library serves both). Warnings are errors in the gcc build (make build); clang's extra
# warnings (e.g. -Wunused-const-variable) are shown here but do not stop the sanitizer run.
# (ccache: paths relative to the checkout and the folder not hashed, so another clone of the
# same sources reuses the objects despite -g.)
sanitize-build: deps
	@CCACHE_BASEDIR=$(CURDIR) CCACHE_NOHASHDIR=1 CC=clang CXX=clang++ cmake -S . -B $(SANITIZE_BUILD) $(call generator,$(SANITIZE_BUILD)) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" \
	    -DPRISM_SANITIZE=ON -DPRISM_BUILD_FUZZ=ON -DPRISM_WERROR=OFF $(FAST_BUILD_FLAGS) $(CMAKE_FLAGS) >/dev/null
	@CCACHE_BASEDIR=$(CURDIR) CCACHE_NOHASHDIR=1 cmake --build $(SANITIZE_BUILD) -j $(JOBS)

# The whole suite under ASan + UBSan, and the fuzz smoke runs. LeakSanitizer's suppressions
# (Mesa and LLVM only) come from CMake with every test. One test is left out: the million-triangle
# Embree comparison, a benchmark at scale (minutes under ASan); the same BVH build and traversal
# are held to Embree and to brute force by the smaller raycast tests, which do run.
SANITIZE_SKIP ?= ^raycast\.Embree\.SameHitsAndSpeedOnMillionTriangles$$
sanitize: sanitize-build
	cd $(SANITIZE_BUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	    ctest --output-on-failure -j $(JOBS) -E '$(SANITIZE_SKIP)'

valgrind: build
	@scripts/valgrind-demo.sh $(BUILD)/prism

# A long fuzzing run (FUZZ_SECONDS per target, at low priority), corpora kept in
# $(SANITIZE_BUILD)/fuzz/corpus; findings land in $(SANITIZE_BUILD)/fuzz/findings.
fuzz: sanitize-build
	@scripts/fuzz.sh $(SANITIZE_BUILD) $(FUZZ_SECONDS)

# The side-by-side comparison (docs/PERFORMANCE.md): prism vs llvmpipe and Embree in one run,
# the table on stdout, the rows in $(BUILD)/bench/scenes.csv, the plots in $(BUILD)/bench/ (a run
# leaves the checkout clean). `make bench-docs` (or `make bench BENCH_DOCS=1`) then copies the
# plots into docs/, for a run whose figures go to docs/PERFORMANCE.md.
# BENCH_ARGS=--quick for a short run, --full for every scene x resolution x thread count.
# Then PNG encoding by level and model loading in MB/s (bench/io.cpp), and the end-to-end table
# (bench/e2e.py: whole `prism render FILE -o out.png` processes against the OSMesa program and
# f3d under Xvfb; E2E_ARGS="--runs 3" shortens it).
# The Python comparison (bench/python/bench_python.py: prism's package against moderngl, VTK and
# Open3D, each that runs headless) follows; PY_BENCH_ARGS="--frames 20" shortens it.
BENCH_ARGS ?=
BENCH_DOCS ?=
BENCH_PLOTS = $(BUILD)/bench/perf-triangles.png $(BUILD)/bench/perf-pixels.png
PY_BENCH_ARGS ?=
E2E_ARGS ?=
bench:
	@scripts/install-deps.sh --bench
	@cmake -S . -B $(BUILD) $(call generator,$(BUILD)) -DCMAKE_BUILD_TYPE=Release -DPRISM_BUILD_BENCH=ON >/dev/null
	@cmake --build $(BUILD) -j $(JOBS) --target prism prism_bench_scenes prism_bench_micro prism_bench_io prism_bench_osmesa_render
	./$(BUILD)/bench/prism_bench_scenes $(BENCH_ARGS) --csv $(BUILD)/bench/scenes.csv
	/usr/bin/python3 bench/plot.py $(BUILD)/bench/scenes.csv $(BUILD)/bench
	$(if $(BENCH_DOCS),cp $(BENCH_PLOTS) docs/ && echo "prism: copied the plots into docs/")
	./$(BUILD)/bench/prism_bench_io
	/usr/bin/python3 bench/e2e.py $(BUILD) $(E2E_ARGS) --csv $(BUILD)/bench/e2e.csv
	@cmake --build $(BUILD) -j $(JOBS) --target prism_python
	/usr/bin/python3 bench/python/bench_python.py --build $(BUILD) $(PY_BENCH_ARGS)

# Copies the last `make bench` run's plots into docs/ (run `make bench` first).
bench-docs:
	@test -f $(BUILD)/bench/perf-triangles.png || { echo "prism: no plots in $(BUILD)/bench/; run make bench first" >&2; exit 1; }
	cp $(BENCH_PLOTS) docs/

clean:
	rm -rf $(BUILD) $(SANITIZE_BUILD)
