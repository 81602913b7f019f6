# Benchmarks (PRISM_BUILD_BENCH=ON):
#   prism_bench_micro   Google Benchmark kernels: every bench/micro/*.cpp in one program
#   prism_bench_scenes  prism vs the references (OSMesa/llvmpipe, Embree) on the same scenes, one run
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(embree 3 CONFIG REQUIRED)

# The references (shared with the tests, compiled here so the benchmarks do not need the test
# build) and the benchmark meshes.
add_library(prism_bench_support STATIC
  ${PROJECT_SOURCE_DIR}/tests/support/osmesa_reference.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/raycast_embree.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/raycast_models.cpp
  ${PROJECT_SOURCE_DIR}/tests/support/texture_gl.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/bench_meshes.cpp)
target_include_directories(prism_bench_support PUBLIC
  ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(prism_bench_support PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_bench_support PUBLIC prism_lib PkgConfig::OSMESA embree)
target_compile_definitions(prism_bench_support PUBLIC
  PRISM_HAVE_OSMESA=1 PRISM_HAVE_EMBREE=1
  PRISM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRISM_BINARY_DIR="${PROJECT_BINARY_DIR}"
  PRISM_ASSIMP_MODELS="/usr/share/assimp/models")

file(GLOB PRISM_MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp)
add_executable(prism_bench_micro ${PRISM_MICRO_SOURCES})
target_compile_options(prism_bench_micro PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_bench_micro PRIVATE prism_bench_support benchmark::benchmark benchmark::benchmark_main)

add_executable(prism_bench_scenes scenes.cpp)
target_compile_options(prism_bench_scenes PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_bench_scenes PRIVATE prism_bench_support)

# PNG encoding by level and model loading in MB/s, against references in the same run (stb,
# libspng, tinyobjloader, tinygltf, reading the file).
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
find_package(tinyobjloader REQUIRED)
add_executable(prism_bench_io io.cpp)
target_compile_options(prism_bench_io PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_bench_io PRIVATE prism_bench_support PkgConfig::SPNG PkgConfig::STB tinyobjloader::tinyobjloader)
if(TARGET TinyGLTF::TinyGLTF)
  target_link_libraries(prism_bench_io PRIVATE TinyGLTF::TinyGLTF)
endif()

# The OpenGL reference of the end-to-end benchmark (bench/e2e.py): a whole process that loads a
# model with prism's loader, draws it with OSMesa/llvmpipe and writes a PNG with stb.
add_executable(prism_bench_osmesa_render e2e_osmesa.cpp)
target_compile_options(prism_bench_osmesa_render PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_bench_osmesa_render PRIVATE prism_bench_support PkgConfig::STB)

# The lane layer's choice (docs/ARCHITECTURE.md, "SIMD paths"): the slab test over prism's lane
# types and over Google Highway, compiled for AVX2, in one run. Built when libhwy-dev is there
# (x86-64 builds with PRISM_SIMD); nothing else uses Highway.
pkg_check_modules(HWY IMPORTED_TARGET libhwy)
if(HWY_FOUND AND PRISM_SIMD_X86)
  add_executable(prism_bench_lanes_highway lanes_highway.cpp)
  target_include_directories(prism_bench_lanes_highway PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(prism_bench_lanes_highway PRIVATE ${PRISM_WARNINGS} -ffp-contract=off ${PRISM_SIMD_AVX2_FLAGS} -mpclmul -maes)
  target_link_libraries(prism_bench_lanes_highway PRIVATE PkgConfig::HWY)
endif()
