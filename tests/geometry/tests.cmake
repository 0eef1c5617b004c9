scanmend_add_test(geometry_test
  SOURCES geometry/normals_test.cpp geometry/orient_normals_test.cpp
          geometry/remove_outliers_test.cpp
  DEPENDS scanmend_geometry)
# Orientation on the closed real models needs the PLY reader.
if(TARGET scanmend_io)
  scanmend_add_test(geometry_real_scan_test
    SOURCES geometry/orient_real_scans_test.cpp
    DEPENDS scanmend_geometry scanmend_io)
endif()
