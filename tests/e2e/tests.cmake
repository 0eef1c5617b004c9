# The page of `scanmend serve` (issue 5): its embedding in the binary (web_assets_test, C++), and
# end-to-end browser tests driving Debian's chromium through playwright-core (web/node_modules):
#   e2e_serve  the real `scanmend serve` on the sample: hole, candidate, mirror, apply, undo,
#              apply, save, then the plan's replay by `scanmend fill --plan` gives the same points;
#              plus the hand-drawn region, the keys and the handles
#   e2e_page   the page alone against tests/e2e/mock_server.mjs: the error messages
# The browser tests are SKIPPED (exit code 77) when chromium or web/node_modules is missing
# (scripts/install-deps installs both). Screenshots: <build>/test-artifacts/e2e/.
if(TARGET scanmend_web_assets)
  scanmend_add_test(web_assets_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/web_assets_test.cpp DEPENDS scanmend_web_assets)
  target_compile_definitions(web_assets_test PRIVATE
    SCANMEND_WEB_MANIFEST="${SCANMEND_WEB_ASSETS_MANIFEST}"
    SCANMEND_WEB_THREE_PRESENT=${SCANMEND_WEB_THREE_PRESENT})
endif()

find_program(SCANMEND_NODE node)
set(_e2e_artifacts ${PROJECT_BINARY_DIR}/test-artifacts/e2e)
set(_e2e_env SCANMEND_E2E_ARTIFACTS=${_e2e_artifacts})

function(scanmend_add_e2e_test name script)
  if(SCANMEND_NODE)
    add_test(NAME ${name} COMMAND ${SCANMEND_NODE} ${CMAKE_CURRENT_LIST_DIR}/${script} ${ARGN})
  else()
    add_test(NAME ${name} COMMAND sh -c "echo 'SKIP: node is not installed (run scripts/install-deps)'; exit 77")
  endif()
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS e2e
                                          ENVIRONMENT "${_e2e_env}")
endfunction()

if(TARGET scanmend)
  scanmend_add_e2e_test(e2e_serve serve_e2e.mjs --cli $<TARGET_FILE:scanmend>
                        --sample ${PROJECT_SOURCE_DIR}/samples/chameleon_holes.ply
                        --holes ${PROJECT_SOURCE_DIR}/samples/chameleon_holes.json
                        --work ${PROJECT_BINARY_DIR}/test-artifacts/e2e/work)
endif()
scanmend_add_e2e_test(e2e_page page_e2e.mjs)
