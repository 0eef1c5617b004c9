scanmend_add_module(core
  SOURCES core/error.cpp core/point_cloud.cpp
  DEPENDS Eigen3::Eigen)
