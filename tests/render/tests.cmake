scanmend_add_test(render_test
  SOURCES render/camera_test.cpp render/render_points_test.cpp render/png_test.cpp
          render/compose_grid_test.cpp
  DEPENDS scanmend_render OpenMP::OpenMP_CXX)
# Pictures of the real scans need the PLY reader.
if(TARGET scanmend_io)
  scanmend_add_test(render_scan_test SOURCES render/render_scan_test.cpp
                    DEPENDS scanmend_render scanmend_io)
endif()
