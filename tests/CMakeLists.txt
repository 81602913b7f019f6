find_package(GTest REQUIRED)
include(GoogleTest)

# Test-only references: GLM for matrices, OSMesa for images, Embree for ray hits.
find_package(glm CONFIG QUIET)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
find_package(embree 3 CONFIG QUIET)

# Helpers shared by the test programs (image comparison, the OSMesa reference renderer...).
file(GLOB PRISM_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(prism_test_support STATIC ${PRISM_TEST_SUPPORT})
target_include_directories(prism_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(prism_test_support PUBLIC prism_lib GTest::gtest)
target_compile_options(prism_test_support PRIVATE ${PRISM_WARNINGS})
if(OSMESA_FOUND)
  target_link_libraries(prism_test_support PUBLIC PkgConfig::OSMESA)
  target_compile_definitions(prism_test_support PUBLIC PRISM_HAVE_OSMESA=1)
endif()
if(TARGET embree)
  target_link_libraries(prism_test_support PUBLIC embree)
  target_compile_definitions(prism_test_support PUBLIC PRISM_HAVE_EMBREE=1)
endif()
if(TARGET glm::glm)
  target_link_libraries(prism_test_support PUBLIC glm::glm)
endif()
target_compile_definitions(prism_test_support PUBLIC
  PRISM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PRISM_BINARY_DIR="${PROJECT_BINARY_DIR}"
  PRISM_CLI_PATH="$<TARGET_FILE:prism>"
  PRISM_ASSIMP_MODELS="/usr/share/assimp/models")

# Under the sanitizers, leaks inside Mesa/LLVM (the OSMesa reference) are suppressed, nothing
# else (tests/sanitizer/lsan.supp); every test gets it, so a bare `ctest` in the sanitizer
# build runs as `make sanitize` does.
set(PRISM_TEST_ENVIRONMENT)
if(PRISM_SANITIZE)
  set(PRISM_TEST_ENVIRONMENT ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/lsan.supp:print_suppressions=0")
endif()
set(PRISM_TEST_ENVIRONMENT ${PRISM_TEST_ENVIRONMENT} PARENT_SCOPE)  # install.consumer's too

# Compile options of every test program (the precompiled header below must be built with the
# same ones). Under the sanitizers the test programs' own code is not optimized (about a third
# less compile time for the test files, mostly gtest's templates; the run time is the library's,
# still -O1). (The release build keeps -O3: at -O1 GCC 12 gives false -Wmaybe-uninitialized
# warnings on the tests' aggregates.)
set(PRISM_TEST_OPTIONS ${PRISM_WARNINGS})
# GCC 12 at -O3 reports std::string concatenation in test code as out-of-bounds memcpy
# (-Warray-bounds / -Wstringop-overflow false positives that depend on the length of the
# checkout's path, so one clone builds and another does not): warnings, never errors, in tests.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND PRISM_TEST_OPTIONS -Wno-error=array-bounds -Wno-error=stringop-overflow -Wno-error=stringop-overread)
endif()
if(PRISM_SANITIZE)
  list(APPEND PRISM_TEST_OPTIONS -O0)
endif()

# The headers that nearly every test file includes, precompiled once (an object library of one
# empty file owns the header) and reused by every test program: GoogleTest and the heavy parts
# of the standard library. Test files still include what they use; a build with
# -DPRISM_TEST_PCH=OFF checks that.
if(PRISM_TEST_PCH)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pch_owner.cpp CONTENT "// owns the test programs' precompiled header\n")
  add_library(prism_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/pch_owner.cpp)
  target_compile_options(prism_test_pch PRIVATE ${PRISM_TEST_OPTIONS})
  target_link_libraries(prism_test_pch PRIVATE prism_test_support)
  target_precompile_headers(prism_test_pch PRIVATE
    <gtest/gtest.h> <algorithm> <cmath> <cstdint> <cstdio> <cstring> <filesystem> <fstream>
    <functional> <map> <memory> <random> <regex> <set> <sstream> <string> <vector>)
endif()

# One test program per folder: tests/<folder>/*_test.cpp -> test_<folder>. In a unity build
# (PRISM_UNITY_BUILD, what `make test` uses) a folder's files are compiled eight at a time, but
# for the files below, whose file-local helpers have the same names as another file's in the
# same folder (testDir, kSize, runJson, busyScene, kInf, makeRay, errorOf...), or that a
# using-declaration of another file would change (scene_file_test's errorOf and
# prism::test::errorOf): they are compiled on their own. A new clash shows as a redefinition
# or ambiguity error in the unity build.
set(PRISM_TEST_UNITY_SKIP
  cli/render_test.cpp cli/render_aov_test.cpp cli/explain_texture_test.cpp
  raster/determinism_test.cpp raycast/intersect_test.cpp
  scene/scene_file_test.cpp scene/texture_scene_test.cpp)
foreach(f IN LISTS PRISM_TEST_UNITY_SKIP)
  set_source_files_properties(${f} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endforeach()
file(GLOB test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS test_dirs)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} AND NOT dir STREQUAL "support" AND NOT dir STREQUAL "golden")
    file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
    if(test_sources)
      add_executable(test_${dir} ${test_sources})
      target_compile_options(test_${dir} PRIVATE ${PRISM_TEST_OPTIONS})
      set_target_properties(test_${dir} PROPERTIES UNITY_BUILD ${PRISM_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
      if(PRISM_UNITY_BUILD AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        # In a unity file every test file is an included file, so GCC would take the fixtures
        # in anonymous namespaces for types of a header (-Wsubobject-linkage).
        target_compile_options(test_${dir} PRIVATE -Wno-subobject-linkage)
      endif()
      if(PRISM_TEST_PCH)
        target_precompile_headers(test_${dir} REUSE_FROM prism_test_pch)
      endif()
      target_link_libraries(test_${dir} PRIVATE prism_test_support GTest::gtest_main)
      add_dependencies(test_${dir} prism)
      gtest_discover_tests(test_${dir} TEST_PREFIX "${dir}." DISCOVERY_TIMEOUT 60
                           PROPERTIES TIMEOUT 600 ${PRISM_TEST_ENVIRONMENT})
    endif()
  endif()
endforeach()

# tests/simd: the lane types' cases compiled once per SIMD path, each file with its path's flags
# (as the library's path units, CMakeLists.txt), outside the unity batches and the precompiled
# header (which is built without those flags).
set(PRISM_LANES_TESTS simd/lanes_scalar_test.cpp simd/lanes_avx2_test.cpp simd/lanes_avx512_test.cpp)
set_source_files_properties(${PRISM_LANES_TESTS} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON SKIP_PRECOMPILE_HEADERS ON
  COMPILE_OPTIONS -ffp-contract=off)
if(PRISM_SIMD_X86)
  set_property(SOURCE simd/lanes_avx2_test.cpp APPEND PROPERTY COMPILE_OPTIONS ${PRISM_SIMD_AVX2_FLAGS})
  set_property(SOURCE simd/lanes_avx512_test.cpp APPEND PROPERTY COMPILE_OPTIONS ${PRISM_SIMD_AVX512_FLAGS})
  set_property(SOURCE simd/lanes_avx2_test.cpp APPEND PROPERTY COMPILE_DEFINITIONS PRISM_TEST_LANES_AVX2=1)
  set_property(SOURCE simd/lanes_avx512_test.cpp APPEND PROPERTY COMPILE_DEFINITIONS PRISM_TEST_LANES_AVX512=1)
endif()

# The PNG writer's files are decoded again by libspng, a second decoder beside stb_image
# (tests/image/png_write_test.cpp).
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
target_link_libraries(test_image PRIVATE PkgConfig::SPNG)

# prism's OBJ reader is compared with tinyobjloader's on the test corpus, an independent
# reference (tests/scene/import_obj_reference_test.cpp).
find_package(tinyobjloader REQUIRED)
target_link_libraries(test_scene PRIVATE tinyobjloader::tinyobjloader)

# The CLI with every SIMD path compiled out (PRISM_NO_SIMD): the rasterizer's AVX2 row kernel,
# assembly pre-pass and 8-lane vertex stage, the texture sampler's SSE2 texel decode, and the
# BVH's choice of path (bvh_traverse.cpp and the CPU check: the scalar kernels only). Those
# files are compiled again without SIMD and linked before libprism.a, so the library's SIMD
# objects are never pulled in; the CLI's own objects are prism's. tests/reliability compares its
# output bytes with prism's (docs/RELIABILITY.md, "Golden images and determinism").
add_executable(prism_scalar $<TARGET_OBJECTS:prism>
  ${PROJECT_SOURCE_DIR}/src/raster/rasterize.cpp
  ${PROJECT_SOURCE_DIR}/src/raster/assembly.cpp
  ${PROJECT_SOURCE_DIR}/src/raster/vertex_stage.cpp
  ${PROJECT_SOURCE_DIR}/src/shading/texture_sample.cpp
  ${PROJECT_SOURCE_DIR}/src/raycast/bvh_traverse.cpp
  ${PROJECT_SOURCE_DIR}/src/simd/cpu.cpp)
target_compile_definitions(prism_scalar PRIVATE PRISM_NO_SIMD=1)
target_include_directories(prism_scalar PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(prism_scalar PRIVATE ${PRISM_WARNINGS})
target_link_libraries(prism_scalar PRIVATE prism_distributed prism_lib nlohmann_json::nlohmann_json)
if(TARGET test_reliability)
  target_compile_definitions(test_reliability PRIVATE PRISM_CLI_SCALAR_PATH="$<TARGET_FILE:prism_scalar>")
  add_dependencies(test_reliability prism_scalar)
endif()

# Under the sanitizers: the suppressions hide Mesa's leaks and nothing of prism's
# (tests/sanitizer/leak_check.cpp says how).
if(PRISM_SANITIZE AND OSMESA_FOUND)
  add_executable(sanitizer_leak_check ${CMAKE_CURRENT_SOURCE_DIR}/sanitizer/leak_check.cpp)
  target_link_libraries(sanitizer_leak_check PRIVATE prism_test_support)
  add_test(NAME sanitizer.mesa_leaks_suppressed COMMAND sanitizer_leak_check)
  add_test(NAME sanitizer.prism_leak_reported COMMAND sanitizer_leak_check leak)
  set_tests_properties(sanitizer.mesa_leaks_suppressed sanitizer.prism_leak_reported PROPERTIES
    TIMEOUT 120 ${PRISM_TEST_ENVIRONMENT})
  # The report must name the function that leaked (and the program checks it was reported).
  set_tests_properties(sanitizer.prism_leak_reported PROPERTIES
    PASS_REGULAR_EXPRESSION "LeakSanitizer: detected memory leaks.*in prism::test::leakPrismMesh.*leak check: leaks reported")
endif()

# ---- distributed rendering under mpirun (tests/distributed/mpi_render.sh) -------------------
# Each test renders once in one process and once with `mpirun -np N prism render --distribute`,
# and compares the files byte for byte (or checks that a failing process ends the job cleanly).
# Registered in the release build only: mpirun starting an ASan-instrumented prism needs the
# sanitizer runtime's options in every process and reports Open MPI's own leaks; the compositing
# code itself runs under the sanitizers in test_distributed (processes simulated in one program).
if(PRISM_MPI AND NOT PRISM_SANITIZE)
  find_program(PRISM_MPIRUN NAMES mpirun mpiexec HINTS ${MPIEXEC_EXECUTABLE})
endif()
if(PRISM_MPI AND NOT PRISM_SANITIZE AND PRISM_MPIRUN)
  set(mpi_script ${CMAKE_CURRENT_SOURCE_DIR}/distributed/mpi_render.sh)
  set(mpi_scratch ${PROJECT_BINARY_DIR}/test-scratch/mpi)
  # name, processes, what the script checks, then prism render's arguments
  set(PRISM_MPI_TESTS
    "sortlast_np1|1|same|--distribute sort-last"
    "sortlast_np2|2|same|--distribute sort-last"
    "sortlast_np3|3|same|--distribute sort-last"
    "sortlast_np4|4|same|--distribute sort-last --depth-out @depth.pfm --id-out @id.pfm"
    "sortlast_msaa_np3|3|same|--distribute sort-last --samples 4 --normal-out @n.pfm"
    "sortlast_empty_share_np4|4|same|@scene:two_objects --distribute sort-last"
    "sortlast_demo_curves_np2|2|same|@demo --distribute sort-last"
    "sortlast_raycast_np3|3|same|--distribute sort-last --renderer raycast --depth-out @depth.pfm --id-out @id.pfm"
    "sortlast_raycast_ssaa_np4|4|same|--distribute sort-last --renderer raycast --samples 4 --normal-out @n.pfm --distance-out @d.pfm"
    "sortlast_raycast_shadows_refused_np2|2|refused:shadow rays need the whole scene|--distribute sort-last --renderer raycast --shadows"
    "sortlast_blend_refused_np2|2|refused:blended materials|--distribute sort-last --mat-opacity 0.5"
    "sortlast_shadowmaps_refused_np2|2|refused:shadow maps need every occluder|--distribute sort-last --shadows"
    "tiles_shadowmaps_np3|3|same|@demo --distribute tiles --shadows --shadow-filter pcf 3"
    "tiles_blend_np3|3|same|--distribute tiles --mat-opacity 0.5 --transparency oit --samples 4"
    "tiles_np2|2|same|--distribute tiles"
    "tiles_np3|3|same|--distribute tiles --samples 4 --depth-out @depth.pfm"
    "tiles_raycast_np4|4|same|--distribute tiles --renderer raycast --shadows --bounces 2"
    "frames_np3|3|frames|--distribute frames --orbit 5"
    "frames_raycast_np2|2|frames|--distribute frames --orbit 3 --renderer raycast"
    "frames_camera_list_np3|3|frames|@scene:cameras --distribute frames --depth-out @depth.png"
    "fail_load_np3|3|fail:1|--distribute sort-last"
    "fail_render_np4|4|fail:2:render|--distribute tiles"
    "fail_exit_np2|2|fail:1:exit|--distribute sort-last"
    "max_triangles_np4|4|limit|--distribute sort-last"
    "stl_ranges_np3|3|same|@stl:90x40 --distribute sort-last --id-out @id.pfm --normal-out @n.pfm --samples 2"
    "stl_ranges_raycast_fit_np2|2|same|@stl:60x30 --distribute sort-last --renderer raycast --fit --depth-out @d.pfm"
    "stl_ranges_max_triangles_np4|4|limit|@stl:150x80 --distribute sort-last"
    "stl_scene_ranges_np3|3|same|@stlscene --distribute sort-last --id-out @id.pfm --normal-out @n.pfm --samples 2"
    "stl_scene_ranges_raycast_np2|2|same|@stlscene --distribute sort-last --renderer raycast --depth-out @d.pfm"
    "stl_scene_ranges_max_triangles_np4|4|limit|@stlscene --distribute sort-last"
    "ply_ranges_quads_np3|3|same|@ply:90x40:quads --distribute sort-last --id-out @id.pfm --normal-out @n.pfm --samples 2"
    "ply_ranges_be_raycast_fit_np2|2|same|@ply:60x30:be --distribute sort-last --renderer raycast --fit --depth-out @d.pfm"
    "ply_ranges_max_triangles_np4|4|limit|@ply:150x80:quads --distribute sort-last"
    "ply_scene_ranges_np3|3|same|@plyscene --distribute sort-last --id-out @id.pfm --normal-out @n.pfm --samples 2"
    "ply_scene_ranges_raycast_np2|2|same|@plyscene --distribute sort-last --renderer raycast --depth-out @d.pfm"
    "ply_ranges_bad_index_np3|3|error|@plybad:index --distribute sort-last"
    "ply_ranges_truncated_np2|2|error|@plybad:truncated --distribute sort-last")
  foreach(spec IN LISTS PRISM_MPI_TESTS)
    string(REPLACE "|" ";" parts "${spec}")
    list(GET parts 0 name)
    list(GET parts 1 np)
    list(GET parts 2 check)
    list(GET parts 3 args)
    separate_arguments(args UNIX_COMMAND "${args}")
    add_test(NAME distributed.mpi.${name}
      COMMAND bash ${mpi_script} $<TARGET_FILE:prism> ${PRISM_MPIRUN} ${np} ${check} ${mpi_scratch}/${name} ${args})
    set_tests_properties(distributed.mpi.${name} PROPERTIES TIMEOUT 120 LABELS mpi)
  endforeach()
endif()

# A build without MPI says so: the tool's objects linked with the Session of a build without
# MPI (two small files, instead of configuring a second build with -DPRISM_MPI=OFF).
if(PRISM_MPI)
  add_executable(prism_nompi $<TARGET_OBJECTS:prism> ${PROJECT_SOURCE_DIR}/src/distributed/mpi/session_none.cpp
                 ${PROJECT_SOURCE_DIR}/src/distributed/mpi/composite.cpp)
  target_include_directories(prism_nompi PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(prism_nompi PRIVATE ${PRISM_WARNINGS})
  target_link_libraries(prism_nompi PRIVATE prism_lib nlohmann_json::nlohmann_json)
  set(PRISM_NOMPI_CLI $<TARGET_FILE:prism_nompi>)
else()
  set(PRISM_NOMPI_CLI $<TARGET_FILE:prism>)
endif()
add_test(NAME distributed.without_mpi_says_so
  COMMAND bash -c "out=$(\"$0\" render --distribute tiles -o \"$1\" 2>&1); s=$?; echo \"$out\"; [ $s -eq 1 ] && [ ! -e \"$1\" ] && echo \"$out\" | grep -q 'this build of prism has no MPI'"
          ${PRISM_NOMPI_CLI} ${PROJECT_BINARY_DIR}/test-scratch/nompi.png)
set_tests_properties(distributed.without_mpi_says_so PROPERTIES TIMEOUT 60 ${PRISM_TEST_ENVIRONMENT})

# The web page (web/): its own emscripten build, Node and Chromium tests; release build only.
if(NOT PRISM_SANITIZE)
  include(${CMAKE_CURRENT_SOURCE_DIR}/web/web_tests.cmake)
endif()

# ---- the portable build (tests/portable/no_intrinsics.sh) ------------------------------------
# With -DPRISM_SIMD=OFF no library translation unit includes an intrinsics header: each source
# such a build compiles goes through this compiler's preprocessor with PRISM_NO_SIMD. Registered
# in the release build only: what the preprocessor includes does not depend on the sanitizers.
if(NOT PRISM_SANITIZE)
  add_test(NAME portable.no_intrinsics_without_simd
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/portable/no_intrinsics.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR}
                   ${PRISM_SIMD_PATH_SOURCES})
  set_tests_properties(portable.no_intrinsics_without_simd PROPERTIES TIMEOUT 300)
endif()
