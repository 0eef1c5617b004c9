# The local web app of `scanmend serve` (issue 5): request handlers over plain structs
# (serve_app.cpp and api_*.cpp, testable without sockets) and the cpp-httplib binding
# (http_server.cpp, the only file that includes httplib.h). The page's assets are a separate
# generated target (cmake/web_assets.cmake) that the CLI links; the app takes their lookup as a
# function, so this library does not depend on them.
#
# Debian's cpp-httplib is compiled into libcpp-httplib.so; its pkg-config flags (the OpenSSL,
# zlib and brotli support macros, which change the layout of its classes) must be the ones it
# was built with.
set(SCANMEND_SERVE_SOURCES
  serve/fill_history.cpp serve/http_error.cpp serve/serve_app.cpp serve/api_cloud.cpp
  serve/api_select.cpp serve/api_fill.cpp serve/http_server.cpp)
# The plan file (fill_plan_json.h) is built by the fill module (src/fill/plan.cmake).
scanmend_add_module(serve
  SOURCES ${SCANMEND_SERVE_SOURCES}
  DEPENDS scanmend_fill scanmend_select scanmend_io scanmend_detect nlohmann_json::nlohmann_json
          cpp-httplib)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SCANMEND_HTTPLIB REQUIRED cpp-httplib)
set_source_files_properties(serve/http_server.cpp PROPERTIES
  COMPILE_OPTIONS "${SCANMEND_HTTPLIB_CFLAGS_OTHER}")
