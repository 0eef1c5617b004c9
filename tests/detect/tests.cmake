scanmend_add_test(detect_test
  SOURCES detect/open_fan_test.cpp detect/detect_holes_test.cpp detect/hole_centre_test.cpp detect/open_scan_test.cpp
          detect/range_image_test.cpp
  DEPENDS scanmend_detect scanmend_io OpenMP::OpenMP_CXX)
