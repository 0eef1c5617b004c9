# The fill module: the umbrella Laplacian and Laplace warp (below), and the hole-filling
# pipeline that assembles detection, selection, alignment and the warp (pipeline.cmake).
set(SCANMEND_FILL_PIPELINE_SOURCES "")
set(SCANMEND_FILL_PIPELINE_DEPENDS "")
set(SCANMEND_FILL_PLAN_SOURCES "")
set(SCANMEND_FILL_DONOR_SOURCES "")
include(${CMAKE_CURRENT_LIST_DIR}/pipeline.cmake OPTIONAL)
# The plan file (fill_plan_json.h, issue 5), when present.
include(${CMAKE_CURRENT_LIST_DIR}/plan.cmake OPTIONAL)
# Candidate patches from other scans (donors.h, issue 6).
include(${CMAKE_CURRENT_LIST_DIR}/donors.cmake OPTIONAL)
scanmend_add_module(fill
  SOURCES fill/umbrella_laplacian.cpp fill/laplace_warp.cpp ${SCANMEND_FILL_PIPELINE_SOURCES}
          ${SCANMEND_FILL_PLAN_SOURCES} ${SCANMEND_FILL_DONOR_SOURCES}
  DEPENDS scanmend_spatial OpenMP::OpenMP_CXX ${SCANMEND_FILL_PIPELINE_DEPENDS})
