scanmend_add_test(fill_holes_test SOURCES fill/fill_holes_test.cpp
  DEPENDS scanmend_fill OpenMP::OpenMP_CXX)
