# Offscreen point-splat renderer and PNG codec (libpng), for `scanmend render` and the report.
find_package(PNG REQUIRED)
scanmend_add_module(render
  SOURCES render/camera.cpp render/compose_grid.cpp render/draw_text.cpp render/image.cpp
          render/png.cpp render/point_spacing.cpp render/render_points.cpp
  DEPENDS scanmend_core scanmend_spatial PNG::PNG OpenMP::OpenMP_CXX)
