# The web page's tests (web/, docs/WEB.md), CTest label "web", in the release build only: the
# WebAssembly build is its own emscripten build (scripts/web-build.sh), and the browser test
# drives Chromium, neither of which an ASan/UBSan build of the native library would check.
#   web.build           builds the page into build/web/dist (the fixture the others need)
#   web.node.*          the WebAssembly build renders with the same bytes as the native one
#   web.browser         the page in headless Chromium through playwright-core: load, orbit by a
#                       mouse drag, switch shading, click a pixel, compare with the native render
find_program(PRISM_EMCC emcc)
find_program(PRISM_NODE node)
set(PRISM_WEB_BUILD ${PROJECT_BINARY_DIR}/web CACHE PATH "Where web.build builds the page (scripts/web-build.sh)")
if(NOT PRISM_EMCC OR NOT PRISM_NODE)
  add_test(NAME web.skipped COMMAND ${CMAKE_COMMAND} -E echo
           "prism: skipped the web tests: emscripten (emcc) or node is not installed; scripts/install-deps.sh installs them")
  set_tests_properties(web.skipped PROPERTIES LABELS web)
  return()
endif()

add_test(NAME web.build COMMAND ${PROJECT_SOURCE_DIR}/scripts/web-build.sh ${PRISM_WEB_BUILD})
# A cold build compiles emscripten's system libraries too (docs/WEB.md gives the time).
set_tests_properties(web.build PROPERTIES FIXTURES_SETUP web LABELS web TIMEOUT 1500 ENVIRONMENT JOBS=2)

function(prism_web_same_bytes name wasm_scene wasm_state)
  cmake_parse_arguments(PARSE_ARGV 3 opt "" "MAX_DIFF;MAX_PIXELS" "")
  set(tolerance)
  if(DEFINED opt_MAX_DIFF)
    set(tolerance -DMAX_DIFF=${opt_MAX_DIFF} -DMAX_PIXELS=${opt_MAX_PIXELS})
  endif()
  add_test(NAME web.node.${name} COMMAND ${CMAKE_COMMAND} ${tolerance}
    -DPRISM=$<TARGET_FILE:prism> -DNODE=${PRISM_NODE} -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/web/render_node.mjs
    -DDIST=${PRISM_WEB_BUILD}/dist -DWORK=${PROJECT_BINARY_DIR}/test-scratch/web/${name}
    "-DNATIVE_ARGS=${opt_UNPARSED_ARGUMENTS}" "-DWASM_SCENE=${wasm_scene}" "-DWASM_STATE=${wasm_state}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/web/same_bytes.cmake)
  set_tests_properties(web.node.${name} PROPERTIES FIXTURES_REQUIRED web LABELS web TIMEOUT 300)
endfunction()
prism_web_same_bytes(DemoSameBytes "" "{}")
# The ray caster's demo: one pixel of 518400 differs by 1 in one channel (docs/WEB.md, "Tests").
prism_web_same_bytes(DemoRaycastNearlySameBytes "" "{\"renderer\":\"raycast\",\"settings\":{\"shadows\":true}}"
                     MAX_DIFF 1 MAX_PIXELS 4 --renderer raycast --shadows)
prism_web_same_bytes(WusonSameBytes "/scenes/wuson.json" "{}" ${PROJECT_SOURCE_DIR}/scenes/wuson.json)

# playwright-core comes from npm into build/web/node_modules (scripts/install-deps.sh).
find_program(PRISM_CHROMIUM NAMES chromium chromium-browser)
add_test(NAME web.browser COMMAND ${PRISM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_test.mjs
  --dist ${PRISM_WEB_BUILD}/dist --prism $<TARGET_FILE:prism> --modules ${PROJECT_BINARY_DIR}/web/node_modules
  --chromium ${PRISM_CHROMIUM} --work ${PROJECT_BINARY_DIR}/test-scratch/web/browser)
set_tests_properties(web.browser PROPERTIES FIXTURES_REQUIRED web LABELS web TIMEOUT 300)
