# The fill module: the umbrella Laplacian and Laplace warp (below), and the hole-filling
# pipeline that assembles detection, selection, alignment and the warp (pipeline.cmake).
set(SCANMEND_FILL_PIPELINE_SOURCES "")
set(SCANMEND_FILL_PIPELINE_DEPENDS "")
include(${CMAKE_CURRENT_LIST_DIR}/pipeline.cmake OPTIONAL)
scanmend_add_module(fill
  SOURCES fill/umbrella_laplacian.cpp fill/laplace_warp.cpp ${SCANMEND_FILL_PIPELINE_SOURCES}
  DEPENDS scanmend_spatial OpenMP::OpenMP_CXX ${SCANMEND_FILL_PIPELINE_DEPENDS})
