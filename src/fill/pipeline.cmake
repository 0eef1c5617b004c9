# The hole-filling pipeline (issue 4): detection, selection, alignment and the Laplace warp.
set(SCANMEND_FILL_PIPELINE_SOURCES
  fill/fill_preparation.cpp fill/hole_setup.cpp fill/place_patch.cpp fill/copy_fill.cpp
  fill/fill_holes.cpp fill/patch_preview.cpp fill/smooth_fill.cpp fill/resample.cpp
  fill/fill_report_json.cpp fill/cover_remainder.cpp fill/lattice_samples.cpp
  fill/match_noise.cpp fill/depth_levels.cpp fill/rim_implicit.cpp
  fill/implicit_heights.cpp fill/exemplar_inpainting.cpp fill/color_synthesis.cpp)
set(SCANMEND_FILL_PIPELINE_DEPENDS
  scanmend_detect scanmend_select scanmend_align scanmend_geometry nlohmann_json::nlohmann_json)
