# Patch selection (paper §5.1–5.3). The principal-curvature sources (§5.2.1) are owned
# separately and listed by curvature.cmake in SCANMEND_SELECT_CURVATURE_SOURCES.
set(SCANMEND_SELECT_CURVATURE_SOURCES "")
include(${CMAKE_CURRENT_LIST_DIR}/curvature.cmake OPTIONAL)
set(SCANMEND_SELECT_DEPENDS scanmend_spatial scanmend_core OpenMP::OpenMP_CXX)
if(TARGET scanmend_geometry)
  list(PREPEND SCANMEND_SELECT_DEPENDS scanmend_geometry)
endif()
scanmend_add_module(select
  SOURCES
    select/local_frame.cpp
    select/region_grow.cpp
    select/ball_graph.cpp
    select/four_sided_patch.cpp
    select/parameterize_patch.cpp
    select/patch_signature.cpp
    select/polar_descriptor.cpp
    select/candidate_patches.cpp
    select/rank_candidates.cpp
    select/coarse_cloud.cpp
    select/select_by_curve.cpp
    ${SCANMEND_SELECT_CURVATURE_SOURCES}
  DEPENDS ${SCANMEND_SELECT_DEPENDS})
