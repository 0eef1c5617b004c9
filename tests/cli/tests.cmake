# End-to-end tests of the scanmend command line: exit codes, one-line errors, outputs written
# atomically, inputs never changed.
if(TARGET scanmend)
  scanmend_add_test(cli_test SOURCES cli/cli_test.cpp DEPENDS scanmend_io)
  target_compile_definitions(cli_test PRIVATE SCANMEND_CLI="$<TARGET_FILE:scanmend>"
                                              SCANMEND_SAMPLE="${PROJECT_SOURCE_DIR}/samples/chameleon_holes.ply")
  add_dependencies(cli_test scanmend)
endif()
