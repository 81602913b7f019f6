# CTest script (tests/web/web_tests.cmake): one scene rendered by the native build and by the
# WebAssembly build under Node, the two colour images compared byte for byte (as PPM).
#   -DPRISM=prism -DNODE=node -DSCRIPT=render_node.mjs -DDIST=build/web/dist -DWORK=dir
#   -DNATIVE_ARGS="render flags;..." -DWASM_SCENE=path-in-the-module -DWASM_STATE=json
#   [-DMAX_DIFF=n -DMAX_PIXELS=m]: instead of the same bytes, at most m pixels may differ, by at
#   most n in a channel (the ray caster: docs/WEB.md, "Tests", says why)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${PRISM} render ${NATIVE_ARGS} -q -o ${WORK}/native.ppm RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "prism render ${NATIVE_ARGS} failed (${rc})")
endif()
execute_process(COMMAND ${NODE} --no-experimental-fetch ${SCRIPT} ${DIST} ${WORK}/wasm.ppm "${WASM_SCENE}" "${WASM_STATE}"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the WebAssembly render under Node failed (${rc})")
endif()
if(DEFINED MAX_DIFF)
  execute_process(COMMAND ${PRISM} diff ${WORK}/native.ppm ${WORK}/wasm.ppm --max-diff ${MAX_DIFF} --out ${WORK}/where.png
                  OUTPUT_VARIABLE report RESULT_VARIABLE within)
  string(REGEX MATCH "differing_pixels=([0-9]+)" _ "${report}")
  message(STATUS "native vs WebAssembly: ${report}")
  if(NOT within EQUAL 0 OR CMAKE_MATCH_1 GREATER MAX_PIXELS)
    message(FATAL_ERROR "the WebAssembly build's image differs from the native one by more than ${MAX_DIFF} in a channel "
                        "or in more than ${MAX_PIXELS} pixels (${WORK}/where.png shows where)")
  endif()
  return()
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/native.ppm ${WORK}/wasm.ppm RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  execute_process(COMMAND ${PRISM} diff ${WORK}/native.ppm ${WORK}/wasm.ppm --out ${WORK}/where.png)
  message(FATAL_ERROR "the WebAssembly build's image differs from the native one (${WORK}/where.png shows where)")
endif()
message(STATUS "same bytes: ${WORK}/native.ppm and ${WORK}/wasm.ppm")
