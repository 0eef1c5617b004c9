scanmend_add_module(detect
  SOURCES detect/detect_holes.cpp detect/open_fan.cpp detect/boundary_curves.cpp
          detect/sparse_grid.cpp detect/holes_json.cpp
          detect/outliers.cpp detect/rim_geometry.cpp detect/hole_record.cpp detect/rim_curves.cpp detect/fronts.cpp
          detect/range_image.cpp detect/image_holes.cpp
  DEPENDS scanmend_geometry scanmend_spatial scanmend_core Eigen3::Eigen OpenMP::OpenMP_CXX
          nlohmann_json::nlohmann_json)
