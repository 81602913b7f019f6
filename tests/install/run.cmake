# tests/install/run.cmake -- the install test (CTest "install.consumer"): installs the build tree
# into a temporary prefix, checks the installed files, then builds the installed example
# against it twice, with find_package(prism) and with pkg-config, and runs both programs.
#   cmake -DPRISM_BUILD_DIR=... -DPRISM_SOURCE_DIR=... -DPRISM_WORK_DIR=... -P run.cmake
foreach(var PRISM_BUILD_DIR PRISM_SOURCE_DIR PRISM_WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run.cmake: ${var} is not set")
  endif()
endforeach()
if(NOT CMAKE_CXX_COMPILER)
  set(CMAKE_CXX_COMPILER c++)
endif()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${PRISM_WORK_DIR})
set(prefix ${PRISM_WORK_DIR}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${PRISM_BUILD_DIR} --prefix ${prefix})

# What a user gets.
file(GLOB_RECURSE pc_file ${prefix}/*/prism.pc)
file(GLOB_RECURSE config_file ${prefix}/*/prismConfig.cmake)
file(GLOB_RECURSE archive ${prefix}/*/libprism.a)
foreach(f ${prefix}/bin/prism ${prefix}/include/prism/prism.h ${prefix}/include/prism/scene/scene.h
          ${prefix}/share/man/man1/prism.1 ${prefix}/share/bash-completion/completions/prism
          ${prefix}/share/doc/prism/examples/hello_prism.cpp "${pc_file}" "${config_file}" "${archive}")
  if(NOT EXISTS "${f}" OR f STREQUAL "")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
run("installed prism --version" ${prefix}/bin/prism --version)
if(NOT run_output MATCHES "^prism [0-9]+\\.[0-9]+\\.[0-9]+")
  message(FATAL_ERROR "prism --version printed '${run_output}'")
endif()

function(check_hello exe tag)
  run("${tag}: running hello_prism" ${exe} ${PRISM_WORK_DIR}/${tag}.png)
  if(NOT run_output MATCHES "wrote [^\n]*${tag}.png \\(320 x 240\\)\npixel 160,100 = [0-9]+ [0-9]+ [0-9]+ depth 0\\.[0-9]+\n")
    message(FATAL_ERROR "${tag}: unexpected output:\n${run_output}")
  endif()
  if(NOT EXISTS ${PRISM_WORK_DIR}/${tag}.png)
    message(FATAL_ERROR "${tag}: hello_prism wrote no PNG")
  endif()
  message(STATUS "${tag}: ${run_output}")
endfunction()

# 1. CMake: find_package(prism) from the installed prefix only.
set(examples ${prefix}/share/doc/prism/examples)
set(launcher)
find_program(CCACHE ccache)
if(CCACHE)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${CCACHE})
endif()
run("configuring the examples with find_package(prism)"
    ${CMAKE_COMMAND} -S ${examples} -B ${PRISM_WORK_DIR}/cmake-build -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} ${launcher})
run("building the examples" ${CMAKE_COMMAND} --build ${PRISM_WORK_DIR}/cmake-build)
check_hello(${PRISM_WORK_DIR}/cmake-build/hello_prism find_package)

# 2. pkg-config: the static library's dependencies come with --static.
get_filename_component(pc_dir "${pc_file}" DIRECTORY)
run("pkg-config" ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pc_dir}
    pkg-config --cflags --libs --static prism)
string(STRIP "${run_output}" flags)
separate_arguments(flags UNIX_COMMAND "${flags}")
set(compiler ${CMAKE_CXX_COMPILER})
if(CCACHE)
  set(compiler ${CCACHE} ${CMAKE_CXX_COMPILER})
endif()
run("compiling with pkg-config's flags" ${compiler} -std=c++20 -O1 ${examples}/hello_prism.cpp ${flags}
    -o ${PRISM_WORK_DIR}/hello_pkgconfig)
check_hello(${PRISM_WORK_DIR}/hello_pkgconfig pkgconfig)
