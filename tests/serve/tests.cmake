# `scanmend serve` (issue 5): the request handlers without sockets, the undo/redo history, the
# plan JSON, the real server on a free loopback port, the CLI's replay of a saved plan, and
# `scanmend serve` as a process.
set(_serve_sample_defs
  SCANMEND_SAMPLE_PLY="${PROJECT_SOURCE_DIR}/samples/chameleon_holes.ply"
  SCANMEND_SAMPLE_HOLES="${PROJECT_SOURCE_DIR}/samples/chameleon_holes.json")
scanmend_add_test(serve_test
  SOURCES serve/serve_app_test.cpp serve/fill_history_test.cpp serve/plan_json_test.cpp
  DEPENDS scanmend_serve)
target_compile_definitions(serve_test PRIVATE ${_serve_sample_defs})

# The only test that includes httplib.h: the same configuration macros as the library build.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SCANMEND_HTTPLIB REQUIRED cpp-httplib)
scanmend_add_test(serve_http_test SOURCES serve/http_server_test.cpp
  DEPENDS scanmend_serve cpp-httplib)
target_compile_definitions(serve_http_test PRIVATE ${_serve_sample_defs})
target_compile_options(serve_http_test PRIVATE ${SCANMEND_HTTPLIB_CFLAGS_OTHER})

if(TARGET scanmend)
  scanmend_add_test(serve_replay_test SOURCES serve/replay_test.cpp DEPENDS scanmend_serve)
  target_compile_definitions(serve_replay_test PRIVATE ${_serve_sample_defs}
                                                       SCANMEND_CLI="$<TARGET_FILE:scanmend>")
  add_dependencies(serve_replay_test scanmend)

  scanmend_add_test(serve_cli_test SOURCES serve/serve_cli_test.cpp DEPENDS scanmend_serve
                                                                      cpp-httplib)
  target_compile_definitions(serve_cli_test PRIVATE ${_serve_sample_defs}
                                                    SCANMEND_CLI="$<TARGET_FILE:scanmend>")
  target_compile_options(serve_cli_test PRIVATE ${SCANMEND_HTTPLIB_CFLAGS_OTHER})
  add_dependencies(serve_cli_test scanmend)
endif()
