# The learners' web page: the prism library compiled to WebAssembly with emscripten, a thin
# shell over it (web/src/), and the static page (web/page/). Configured by `make web` (and by
# the release build's test suite) with emcmake into build/web; the page lands in
# build/web/dist (and `make web` copies it to web/dist): open it from `python3 -m http.server`.
#
# Single-threaded wasm (no SharedArrayBuffer, so any static server works), the scalar kernels
# (PRISM_NO_SIMD: the SIMD ones are x86 code; both give the same bytes), no glTF (the page
# takes OBJ, PLY and STL). Emscripten's own system libraries come prebuilt with Debian's
# emscripten (scripts/web-build.sh).
cmake_minimum_required(VERSION 3.25)
project(prism_web LANGUAGES C CXX)

if(NOT EMSCRIPTEN)
  message(FATAL_ERROR "web/ is built with emscripten: emcmake cmake -S web -B build/web (or make web)")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 (docs/WEB.md: build time and frame time by optimisation level).
set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "" FORCE)
set(CMAKE_C_FLAGS_RELEASE "-O2" CACHE STRING "" FORCE)
# The library reports bad input by exceptions, which the page catches and shows: WebAssembly's
# own exception handling (Chromium 95+, Node 17+), much cheaper than emscripten's JavaScript one.
add_compile_options(-fwasm-exceptions)
add_link_options(-fwasm-exceptions)

find_program(PRISM_CCACHE ccache)
if(PRISM_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PRISM_CCACHE})
endif()

get_filename_component(PRISM_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

# The library: the same stage folders as the native build (CMakeLists.txt at the top).
set(PRISM_STAGES util simd math geometry shading image scene raster raycast distributed explain api)
set(PRISM_LIB_SOURCES)
foreach(stage IN LISTS PRISM_STAGES)
  file(GLOB stage_sources CONFIGURE_DEPENDS ${PRISM_ROOT}/src/${stage}/*.cpp)
  list(APPEND PRISM_LIB_SOURCES ${stage_sources})
endforeach()
# The PNG writer's libdeflate back end: its wasm counterpart is in src/third_party.cpp.
list(REMOVE_ITEM PRISM_LIB_SOURCES ${PRISM_ROOT}/src/image/deflate.cpp)
# The x86 kernel paths (AVX2, AVX-512) are not for wasm: the scalar path serves (as a build
# with -DPRISM_SIMD=OFF or off x86-64 does).
list(REMOVE_ITEM PRISM_LIB_SOURCES ${PRISM_ROOT}/src/raycast/kernels_avx2.cpp ${PRISM_ROOT}/src/raycast/kernels_avx512.cpp)
file(READ ${PRISM_ROOT}/scenes/demo.json PRISM_DEMO_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PRISM_ROOT}/scenes/demo.json)
configure_file(${PRISM_ROOT}/cmake/demo_scene.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scene.cpp @ONLY)
list(APPEND PRISM_LIB_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scene.cpp)

add_library(prism_wasm_lib STATIC ${PRISM_LIB_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/src/third_party.cpp)
target_include_directories(prism_wasm_lib PUBLIC ${PRISM_ROOT}/include PRIVATE ${PRISM_ROOT}/src /usr/include/stb)
# Debian's header-only libraries, from /usr/include (stb, tinyobjloader, nlohmann-json); the
# rest of /usr/include is the host's and must not be seen, so only these headers are copied.
set(PRISM_WEB_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include)
foreach(h tiny_obj_loader.h nlohmann stb)
  file(COPY /usr/include/${h} DESTINATION ${PRISM_WEB_INCLUDE})
endforeach()
target_include_directories(prism_wasm_lib SYSTEM PUBLIC ${PRISM_WEB_INCLUDE} ${PRISM_WEB_INCLUDE}/stb)
target_compile_definitions(prism_wasm_lib PUBLIC PRISM_NO_SIMD=1)
target_compile_options(prism_wasm_lib PRIVATE -Wall -Wextra -Wno-missing-field-initializers)

# The module: the shell's functions through embind, the gallery scenes and the meshes they name
# embedded in the module's file system (so the page needs no fetch but its own three files).
set(PRISM_WEB_EMBED
  "SHELL:--embed-file ${PRISM_ROOT}/scenes@/scenes"
  "SHELL:--embed-file /usr/share/assimp/models/PLY/Wuson.ply@/usr/share/assimp/models/PLY/Wuson.ply")
file(GLOB PRISM_WEB_SHELL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM PRISM_WEB_SHELL ${CMAKE_CURRENT_SOURCE_DIR}/src/third_party.cpp)
add_executable(prism_web ${PRISM_WEB_SHELL})
set_target_properties(prism_web PROPERTIES OUTPUT_NAME prism SUFFIX .js RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/dist)
target_link_libraries(prism_web PRIVATE prism_wasm_lib)
target_include_directories(prism_web PRIVATE ${PRISM_ROOT}/src)
target_link_options(prism_web PRIVATE --bind -sMODULARIZE=1 -sEXPORT_NAME=createPrism -sALLOW_MEMORY_GROWTH=1
  -sENVIRONMENT=web,node -sEXPORTED_RUNTIME_METHODS=FS ${PRISM_WEB_EMBED})
target_compile_options(prism_web PRIVATE -Wall -Wextra)

# The static page beside the module.
file(GLOB PRISM_WEB_PAGE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/page/*)
add_custom_target(prism_web_page ALL
  COMMAND ${CMAKE_COMMAND} -E copy ${PRISM_WEB_PAGE} ${CMAKE_CURRENT_BINARY_DIR}/dist/
  DEPENDS ${PRISM_WEB_PAGE} COMMENT "Copying the page to dist/")
add_dependencies(prism_web_page prism_web)
