# libFuzzer targets, one per parser (docs/RELIABILITY.md). Built when PRISM_BUILD_FUZZ=ON, with
# clang: the whole project is then compiled with -fsanitize=fuzzer-no-link (coverage
# instrumentation; together with PRISM_SANITIZE, ASan + UBSan), and each target links libFuzzer.
#
# Seed corpora are assembled at configure time into <build>/fuzz/seeds/<target>/ from Debian's
# assimp-testmodels, scenes/ and tests/fuzz/seeds/, files up to 64 KiB. Each target also gets a
# short CTest run (label "fuzz", PRISM_FUZZ_SECONDS each, default 8) that fails on any finding;
# tests/reliability/regressions/ is part of every seed corpus, so past crashes are replayed too.

set(PRISM_FUZZ_SECONDS 8 CACHE STRING "Seconds per target for the fuzz smoke runs in CTest")
set(PRISM_FUZZ_TARGETS obj mtl ply ply_range stl gltf scene image transform)
set(assimp /usr/share/assimp/models)
set(seed_root ${PROJECT_BINARY_DIR}/fuzz/seeds)

function(prism_fuzz_seeds target)
  set(dir ${seed_root}/${target})
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  foreach(pattern IN LISTS ARGN)
    file(GLOB_RECURSE files ${pattern})
    foreach(f IN LISTS files)
      file(SIZE ${f} size)
      if(size LESS_EQUAL 65536)
        # Flattened names: the folder becomes part of the name, so equal names do not collide.
        if(f MATCHES "^${assimp}/")
          file(RELATIVE_PATH rel ${assimp} ${f})
        else()
          file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${f})
        endif()
        string(REPLACE "/" "_" flat ${rel})
        configure_file(${f} ${dir}/${flat} COPYONLY)
      endif()
    endforeach()
  endforeach()
endfunction()

set(own ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
set(regress ${PROJECT_SOURCE_DIR}/tests/reliability/regressions)
prism_fuzz_seeds(obj ${assimp}/OBJ/*.obj ${own}/obj/* ${regress}/*.obj)
prism_fuzz_seeds(mtl ${assimp}/OBJ/*.mtl ${own}/mtl/* ${regress}/*.mtl)
prism_fuzz_seeds(ply ${assimp}/PLY/*.ply ${own}/ply/* ${regress}/*.ply)
prism_fuzz_seeds(ply_range ${assimp}/PLY/*.ply ${own}/ply/* ${regress}/*.ply)
prism_fuzz_seeds(stl ${assimp}/STL/*.stl ${assimp}/STL/*.STL ${own}/stl/* ${regress}/*.stl)
prism_fuzz_seeds(gltf ${assimp}/glTF2/*.gltf ${assimp}/glTF2/*.glb ${own}/gltf/* ${regress}/*.gltf ${regress}/*.glb)
prism_fuzz_seeds(scene ${PROJECT_SOURCE_DIR}/scenes/*.json ${own}/scene/* ${regress}/*.json)
prism_fuzz_seeds(image ${assimp}/*.png ${assimp}/*.jpg ${own}/image/* ${regress}/*.png ${regress}/*.jpg)
prism_fuzz_seeds(transform ${own}/transform/* ${regress}/*.transform)

foreach(t IN LISTS PRISM_FUZZ_TARGETS)
  add_executable(fuzz_${t} ${t}.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(fuzz_${t} PRIVATE prism_lib)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  # The smoke run: new inputs go to a scratch corpus (first folder), seeds are read only.
  set(work ${PROJECT_BINARY_DIR}/fuzz/work/${t})
  add_test(NAME fuzz.${t}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
                   $<TARGET_FILE:fuzz_${t}> -max_total_time=${PRISM_FUZZ_SECONDS} -timeout=60
                   -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1
                   -artifact_prefix=${PROJECT_BINARY_DIR}/fuzz/findings/${t}- ${work} ${seed_root}/${t})
  set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 300)
  file(MAKE_DIRECTORY ${work} ${PROJECT_BINARY_DIR}/fuzz/findings)
endforeach()
