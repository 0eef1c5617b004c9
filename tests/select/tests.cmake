# Patch selection (§5.1–5.3). The curvature tests (§5.2.1) are owned separately.
include(${CMAKE_CURRENT_LIST_DIR}/curvature.cmake OPTIONAL)
scanmend_add_test(select_test
  SOURCES
    select/frame_patch_test.cpp
    select/signature_test.cpp
    select/rank_candidates_test.cpp
    select/select_by_curve_test.cpp
    select/coarse_cloud_test.cpp
    select/region_grow_test.cpp
  DEPENDS scanmend_select OpenMP::OpenMP_CXX)
