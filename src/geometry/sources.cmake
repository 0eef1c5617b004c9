scanmend_add_module(geometry
  SOURCES geometry/estimate_normals.cpp geometry/orient_normals.cpp geometry/remove_outliers.cpp
  DEPENDS scanmend_spatial scanmend_core Eigen3::Eigen OpenMP::OpenMP_CXX)
