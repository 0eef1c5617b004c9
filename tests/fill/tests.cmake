scanmend_add_test(laplace_warp_test SOURCES fill/laplace_test.cpp
  DEPENDS scanmend_fill OpenMP::OpenMP_CXX)
include(${CMAKE_CURRENT_LIST_DIR}/pipeline.cmake OPTIONAL)
include(${CMAKE_CURRENT_LIST_DIR}/donors.cmake OPTIONAL)
