scanmend_add_test(fill_holes_test SOURCES fill/fill_holes_test.cpp
  DEPENDS scanmend_fill OpenMP::OpenMP_CXX)
scanmend_add_test(fill_choice_test SOURCES fill/fill_choice_test.cpp
  DEPENDS scanmend_fill OpenMP::OpenMP_CXX)
scanmend_add_test(fill_cover_test SOURCES fill/fill_cover_test.cpp
  DEPENDS scanmend_fill OpenMP::OpenMP_CXX)
scanmend_add_test(fill_dome_test SOURCES fill/fill_dome_test.cpp
  DEPENDS scanmend_fill OpenMP::OpenMP_CXX)
scanmend_add_test(fill_normals_test SOURCES fill/fill_normals_test.cpp
  DEPENDS scanmend_fill scanmend_detect scanmend_io OpenMP::OpenMP_CXX)
scanmend_add_test(fill_lattice_test SOURCES fill/fill_lattice_test.cpp
  DEPENDS scanmend_fill scanmend_detect OpenMP::OpenMP_CXX)
scanmend_add_test(fill_noise_test SOURCES fill/fill_noise_test.cpp
  DEPENDS scanmend_fill OpenMP::OpenMP_CXX)
scanmend_add_test(fill_edge_test SOURCES fill/fill_edge_test.cpp
  DEPENDS scanmend_fill scanmend_io OpenMP::OpenMP_CXX)
scanmend_add_test(fill_depth_levels_test SOURCES fill/fill_depth_levels_test.cpp
  DEPENDS scanmend_fill scanmend_io OpenMP::OpenMP_CXX)
scanmend_add_test(fill_implicit_test SOURCES fill/fill_implicit_test.cpp
  DEPENDS scanmend_fill scanmend_io OpenMP::OpenMP_CXX)
scanmend_add_test(fill_warp_test SOURCES fill/fill_warp_test.cpp
  DEPENDS scanmend_fill scanmend_io OpenMP::OpenMP_CXX)
scanmend_add_test(exemplar_inpainting_test SOURCES fill/exemplar_inpainting_test.cpp
  DEPENDS scanmend_fill OpenMP::OpenMP_CXX)
scanmend_add_test(fill_color_synthesis_test SOURCES fill/fill_color_synthesis_test.cpp
  DEPENDS scanmend_fill scanmend_detect scanmend_io OpenMP::OpenMP_CXX)
target_compile_definitions(fill_color_synthesis_test PRIVATE
  SCANMEND_ROOM_SAMPLE="${PROJECT_SOURCE_DIR}/samples/room_wall_holes.ply"
  SCANMEND_ROOM_TRUTH="${PROJECT_SOURCE_DIR}/samples/room_wall_holes_truth.ply")
