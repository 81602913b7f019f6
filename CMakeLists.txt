cmake_minimum_required(VERSION 3.25)
project(prism VERSION 0.1.0 LANGUAGES C CXX)

# ---- options -------------------------------------------------------------------------------
option(PRISM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PRISM_WERROR "Treat compiler warnings as errors" OFF)
option(PRISM_BUILD_TESTS "Build the test suite (needs GoogleTest, GLM, OSMesa, Embree)" ON)
option(PRISM_BUILD_BENCH "Build the benchmarks (needs Google Benchmark, OSMesa, Embree)" OFF)
option(PRISM_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
option(PRISM_SIMD "Compile the SIMD kernels (AVX2 rasterizer rows, SSE2 texel decode, the BVH's AVX2 and AVX-512 paths); OFF builds scalar code only, with the same output bytes" ON)

# Build time (docs/RELIABILITY.md, "How long make test takes"): `make test` turns the unity build
# on for its two clean builds; the precompiled test header and lld are on wherever they work.
option(PRISM_UNITY_BUILD "Compile the library and each test program as a few large translation units (faster clean builds; an edit recompiles its whole batch)" OFF)
option(PRISM_TEST_PCH "Precompile the headers every test program uses (GoogleTest and the standard library)" ON)
option(PRISM_LLD "Link with lld when the compiler accepts -fuse-ld=lld" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache, when the machine has it, makes rebuilds of unchanged files free.
# (Precompiled headers are cached too: ccache needs to be told that their time stamps and
# __DATE__ do not matter.)
find_program(PRISM_CCACHE ccache)
if(PRISM_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime ${PRISM_CCACHE})
endif()

# lld links the test programs (static libprism.a, gtest, Embree, OSMesa) several times faster
# than GNU ld; the output is the same program.
if(PRISM_LLD)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld PRISM_HAVE_LLD)
  if(PRISM_HAVE_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

# -Wmissing-field-initializers is off: GCC 12 warns on aggregates whose omitted members have
# default initializers, which is how the scene structs are meant to be filled.
set(PRISM_WARNINGS -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(PRISM_WERROR)
  list(APPEND PRISM_WARNINGS -Werror)
endif()
if(NOT PRISM_SIMD)
  add_compile_definitions(PRISM_NO_SIMD=1)
endif()
if(PRISM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(PRISM_BUILD_FUZZ)
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PRISM_BUILD_FUZZ needs clang (cmake -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# PNG files are compressed with libdeflate (src/image/png_write.cpp; docs/PERFORMANCE.md).
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET libdeflate)
# (tinyobjloader: only the OBJ reference test and prism_bench_io use it; tests/, bench/.)
find_package(nlohmann_json REQUIRED)
find_package(TinyGLTF CONFIG QUIET)

# ---- the library: one folder per stage, every .cpp in src/<stage>/ -------------------------
set(PRISM_STAGES util simd math geometry shading image scene raster raycast distributed explain api)
set(PRISM_LIB_SOURCES)
foreach(stage IN LISTS PRISM_STAGES)
  file(GLOB stage_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${stage}/*.cpp)
  list(APPEND PRISM_LIB_SOURCES ${stage_sources})
endforeach()

# The demo scene is compiled in, so `prism render` with no input needs no files.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/scenes/demo.json PRISM_DEMO_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/demo.json)
configure_file(cmake/demo_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scene.cpp @ONLY)
list(APPEND PRISM_LIB_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scene.cpp)

# SIMD paths (src/simd/lanes.h; docs/ARCHITECTURE.md, "SIMD paths"): each kernel is written once
# over the lane types and compiled once per path, the path units with their own instruction-set
# flags; the path is chosen at run time (src/simd/cpu.cpp). Without PRISM_SIMD, or off x86-64,
# only the scalar units are compiled (no intrinsics header is included: tests/portable).
# -ffp-contract=off everywhere a path is compiled: a multiply-add is fused only where a kernel
# asks for it (simd::fma), on every path alike, so the paths give the same bytes.
set(PRISM_SIMD_PATH_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/raycast/kernels_avx2.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/raycast/kernels_avx512.cpp)
set(PRISM_SIMD_X86 OFF)
if(PRISM_SIMD AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(PRISM_SIMD_X86 ON)
endif()
if(NOT PRISM_SIMD_X86)
  list(REMOVE_ITEM PRISM_LIB_SOURCES ${PRISM_SIMD_PATH_SOURCES})
endif()
set(PRISM_SIMD_AVX2_FLAGS -mavx2 -mfma -mbmi -mbmi2 -mlzcnt -mf16c)
set(PRISM_SIMD_AVX512_FLAGS ${PRISM_SIMD_AVX2_FLAGS} -mavx512f -mavx512bw -mavx512dq -mavx512vl)
set_source_files_properties(src/raycast/kernels_scalar.cpp ${PRISM_SIMD_PATH_SOURCES} PROPERTIES
  SKIP_UNITY_BUILD_INCLUSION ON COMPILE_OPTIONS -ffp-contract=off)
set_property(SOURCE src/raycast/kernels_avx2.cpp APPEND PROPERTY COMPILE_OPTIONS ${PRISM_SIMD_AVX2_FLAGS})
set_property(SOURCE src/raycast/kernels_avx512.cpp APPEND PROPERTY COMPILE_OPTIONS ${PRISM_SIMD_AVX512_FLAGS})

add_library(prism_lib STATIC ${PRISM_LIB_SOURCES})
if(PRISM_SIMD_X86)
  target_compile_definitions(prism_lib PRIVATE PRISM_SIMD_X86_PATHS=1)
endif()
set_target_properties(prism_lib PROPERTIES OUTPUT_NAME prism POSITION_INDEPENDENT_CODE ON
  UNITY_BUILD ${PRISM_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 12)
# The files with SIMD paths or the choice of one stay objects of their own even in a unity build:
# prism_scalar (tests/CMakeLists.txt) links its PRISM_NO_SIMD copies of them in their place.
set_source_files_properties(src/raster/rasterize.cpp src/raster/assembly.cpp src/raster/vertex_stage.cpp
  src/shading/texture_sample.cpp src/raycast/bvh_traverse.cpp src/simd/cpu.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(prism_lib
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(prism_lib PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_lib
  PUBLIC Threads::Threads
  PRIVATE PkgConfig::STB PkgConfig::DEFLATE nlohmann_json::nlohmann_json)
if(TARGET TinyGLTF::TinyGLTF)
  target_link_libraries(prism_lib PRIVATE TinyGLTF::TinyGLTF)
  target_compile_definitions(prism_lib PRIVATE PRISM_HAVE_TINYGLTF=1)
endif()
add_library(prism::prism ALIAS prism_lib)
if(PRISM_SANITIZE)
  # An instrumented library needs the sanitizer runtimes in whatever links it: the flags travel
  # with the target (and its installed export, and the pkg-config file below).
  target_link_options(prism_lib INTERFACE -fsanitize=address,undefined)
endif()

# ---- distributed rendering (MPI) -----------------------------------------------------------
# The work split and compositing are in the library (src/distributed/); the process group and
# the messages (src/distributed/mpi/) are prism_distributed, over Open MPI when PRISM_MPI, else
# a Session that says the build has no MPI (the tool is then unchanged otherwise).
find_package(MPI QUIET COMPONENTS C)
include(CMakeDependentOption)
cmake_dependent_option(PRISM_MPI "Distributed rendering over MPI (prism render --distribute)" ON "MPI_C_FOUND" OFF)
if(PRISM_MPI)
  add_library(prism_distributed STATIC src/distributed/mpi/session_mpi.cpp src/distributed/mpi/composite.cpp)
  target_link_libraries(prism_distributed PUBLIC prism_lib MPI::MPI_C)
  # The C API only (mpi.h would otherwise bring Open MPI's deprecated C++ bindings along).
  target_compile_definitions(prism_distributed PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
else()
  add_library(prism_distributed STATIC src/distributed/mpi/session_none.cpp src/distributed/mpi/composite.cpp)
  target_link_libraries(prism_distributed PUBLIC prism_lib)
endif()
target_include_directories(prism_distributed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(prism_distributed PRIVATE ${PRISM_WARNINGS})

# ---- the command-line tool -----------------------------------------------------------------
file(GLOB PRISM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(prism ${PRISM_CLI_SOURCES})
target_include_directories(prism PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(prism PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism PRIVATE prism_distributed prism_lib nlohmann_json::nlohmann_json)

# ---- the Python package (python/) ------------------------------------------------------------
# Not in the sanitizer build: a Python interpreter cannot load an ASan-instrumented module
# without preloading the runtime, so the pytest suite runs in the release build only.
if(PRISM_SANITIZE)
  set(PRISM_PYTHON_DEFAULT OFF)
else()
  set(PRISM_PYTHON_DEFAULT ON)
endif()
option(PRISM_PYTHON "Build the Python package's extension module (when pybind11 and a Python with numpy are found)" ${PRISM_PYTHON_DEFAULT})
set(PRISM_PYTHON_BUILT OFF)
if(PRISM_PYTHON)
  add_subdirectory(python)
endif()

# ---- tests ---------------------------------------------------------------------------------
if(PRISM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PRISM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ==== library API: version, examples, install and package export ============================
# (find_package(prism) -> prism::prism, pkg-config prism; see docs/LIBRARY.md)
option(PRISM_BUILD_EXAMPLES "Build the example programs under examples/" ON)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Only the file that reports it, so a version bump recompiles one file.
set_source_files_properties(src/api/prism.cpp PROPERTIES COMPILE_DEFINITIONS PRISM_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(prism_lib PROPERTIES EXPORT_NAME prism)
# prism.h is C++20 (designated initializers, defaulted comparisons): consumers get it too.
target_compile_features(prism_lib PUBLIC cxx_std_20)

if(PRISM_BUILD_EXAMPLES)
  add_executable(hello_prism examples/hello_prism.cpp)
  target_compile_options(hello_prism PRIVATE ${PRISM_WARNINGS})
  target_link_libraries(hello_prism PRIVATE prism::prism)
endif()

# The man page and bash completion are printed by the freshly built tool, from its help texts.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/prism.1 ${CMAKE_CURRENT_BINARY_DIR}/prism-completion.bash
  COMMAND prism help --man > ${CMAKE_CURRENT_BINARY_DIR}/prism.1
  COMMAND prism completion bash > ${CMAKE_CURRENT_BINARY_DIR}/prism-completion.bash
  DEPENDS prism
  COMMENT "Generating the prism man page and bash completion from the --help texts")
add_custom_target(prism_docs ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/prism.1 ${CMAKE_CURRENT_BINARY_DIR}/prism-completion.bash)

install(TARGETS prism_lib EXPORT prismTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS prism RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# (prism/distributed/mpi.h is the tool's: its Session is in prism_distributed, which is not installed.)
install(DIRECTORY include/prism DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h" PATTERN "mpi.h" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/prism.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/prism-completion.bash
  DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME prism)
install(FILES examples/hello_prism.cpp examples/CMakeLists.txt DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# CMake package: the static library's private dependencies are found again by the config.
set(PRISM_HAVE_TINYGLTF_DEP OFF)
if(TARGET TinyGLTF::TinyGLTF)
  set(PRISM_HAVE_TINYGLTF_DEP ON)
endif()
set(PRISM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/prism)
install(EXPORT prismTargets NAMESPACE prism:: DESTINATION ${PRISM_CMAKE_DIR})
configure_package_config_file(cmake/prismConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/prismConfig.cmake
  INSTALL_DESTINATION ${PRISM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/prismConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/prismConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/prismConfigVersion.cmake
  DESTINATION ${PRISM_CMAKE_DIR})

# pkg-config: static library, so the dependencies go in Requires.private / Libs.private
# (`pkg-config --static --libs prism`).
set(PRISM_PC_REQUIRES_PRIVATE "stb libdeflate nlohmann_json")
if(PRISM_HAVE_TINYGLTF_DEP)
  string(APPEND PRISM_PC_REQUIRES_PRIVATE " tinygltf")
endif()
# Relocatable: the prefix is found from where the .pc file is (pkg-config's ${pcfiledir}).
file(RELATIVE_PATH PRISM_PC_PREFIX_REL "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" PRISM_PC_PREFIX_REL "${PRISM_PC_PREFIX_REL}")
set(PRISM_PC_LINK_FLAGS "")
if(PRISM_SANITIZE)
  set(PRISM_PC_LINK_FLAGS " -fsanitize=address,undefined")
endif()
configure_file(prism.pc.in ${CMAKE_CURRENT_BINARY_DIR}/prism.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/prism.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(PRISM_BUILD_TESTS)
  # The example's output is checked by tests/api; the install test builds a consumer against
  # a temporary install prefix, with find_package and with pkg-config.
  if(TARGET test_api AND TARGET hello_prism)
    target_compile_definitions(test_api PRIVATE PRISM_HELLO_PATH="$<TARGET_FILE:hello_prism>")
    add_dependencies(test_api hello_prism)
  endif()
  add_test(NAME install.consumer
    COMMAND ${CMAKE_COMMAND} -DPRISM_BUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}
            -DPRISM_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
            -DPRISM_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/test-scratch/install
            -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/install/run.cmake)
  set_tests_properties(install.consumer PROPERTIES TIMEOUT 180 ${PRISM_TEST_ENVIRONMENT})
endif()

# The Python package's pytest suite, against the module in this build tree (python/tests).
# Registered only where the module is built, so never in the sanitizer build (see PRISM_PYTHON).
if(PRISM_BUILD_TESTS AND PRISM_PYTHON_BUILT)
  execute_process(COMMAND ${PRISM_PYTHON_EXECUTABLE} -c "import pytest" RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(pytest_missing EQUAL 0)
    add_test(NAME python.pytest
      COMMAND ${PRISM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/tests)
    set_tests_properties(python.pytest PROPERTIES TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}/python;PRISM_CLI=$<TARGET_FILE:prism>;PYTHONDONTWRITEBYTECODE=1")
  else()
    message(STATUS "prism: the Python tests are not registered: ${PRISM_PYTHON_EXECUTABLE} has no pytest (python3-pytest)")
  endif()
endif()

if(PRISM_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
