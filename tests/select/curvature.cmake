# Principal curvature tests (§5.2.1), included OPTIONAL from tests/select/tests.cmake.
if(TARGET scanmend_select)
  scanmend_add_test(curvature_test SOURCES select/curvature_test.cpp
    DEPENDS scanmend_select OpenMP::OpenMP_CXX)
else()
  # Until the select module exists, build the curvature sources straight into the test.
  scanmend_add_test(curvature_test
    SOURCES select/curvature_test.cpp ${PROJECT_SOURCE_DIR}/src/select/principal_curvatures.cpp
    DEPENDS scanmend_spatial OpenMP::OpenMP_CXX)
endif()
