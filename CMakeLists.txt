cmake_minimum_required(VERSION 3.25)
project(prism VERSION 0.1.0 LANGUAGES C CXX)

# ---- options -------------------------------------------------------------------------------
option(PRISM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PRISM_WERROR "Treat compiler warnings as errors" OFF)
option(PRISM_BUILD_TESTS "Build the test suite (needs GoogleTest, GLM, OSMesa, Embree)" ON)
option(PRISM_BUILD_BENCH "Build the benchmarks (needs Google Benchmark, OSMesa, Embree)" OFF)
option(PRISM_BUILD_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache, when the machine has it, makes rebuilds of unchanged files free.
find_program(PRISM_CCACHE ccache)
if(PRISM_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PRISM_CCACHE})
endif()

# -Wmissing-field-initializers is off: GCC 12 warns on aggregates whose omitted members have
# default initializers, which is how the scene structs are meant to be filled.
set(PRISM_WARNINGS -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(PRISM_WERROR)
  list(APPEND PRISM_WARNINGS -Werror)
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
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(TinyGLTF CONFIG QUIET)

# ---- the library: one folder per stage, every .cpp in src/<stage>/ -------------------------
set(PRISM_STAGES util math geometry shading image scene raster raycast)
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

add_library(prism_lib STATIC ${PRISM_LIB_SOURCES})
set_target_properties(prism_lib PROPERTIES OUTPUT_NAME prism POSITION_INDEPENDENT_CODE ON)
target_include_directories(prism_lib
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(prism_lib PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_lib
  PUBLIC Threads::Threads
  PRIVATE PkgConfig::STB tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json)
if(TARGET TinyGLTF::TinyGLTF)
  target_link_libraries(prism_lib PRIVATE TinyGLTF::TinyGLTF)
  target_compile_definitions(prism_lib PRIVATE PRISM_HAVE_TINYGLTF=1)
endif()
add_library(prism::prism ALIAS prism_lib)

# ---- the command-line tool -----------------------------------------------------------------
file(GLOB PRISM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(prism ${PRISM_CLI_SOURCES})
target_include_directories(prism PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(prism PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism PRIVATE prism_lib nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(prism PRIVATE CLI11::CLI11)
endif()

# ---- tests ---------------------------------------------------------------------------------
if(PRISM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PRISM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PRISM_BUILD_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
