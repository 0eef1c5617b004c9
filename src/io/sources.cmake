# The io module's sources come in two lists: PLY and atomic output (ply.cmake) and the other
# formats, cleaning and the format dispatcher (formats.cmake).
set(SCANMEND_IO_PLY_SOURCES "")
set(SCANMEND_IO_FORMAT_SOURCES "")
include(${CMAKE_CURRENT_LIST_DIR}/ply.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/formats.cmake OPTIONAL)
if(SCANMEND_IO_PLY_SOURCES OR SCANMEND_IO_FORMAT_SOURCES)
  scanmend_add_module(io
    SOURCES ${SCANMEND_IO_PLY_SOURCES} ${SCANMEND_IO_FORMAT_SOURCES}
    DEPENDS scanmend_core)
endif()
