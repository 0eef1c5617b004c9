# io tests come in two fragments, like the module's sources: ply.cmake and formats.cmake.
include(${CMAKE_CURRENT_LIST_DIR}/ply.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/formats.cmake OPTIONAL)
