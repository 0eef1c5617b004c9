add_executable(scanmend
  main.cpp session.cpp terminal_progress.cpp
  cmd_info.cpp cmd_convert.cpp cmd_normals.cpp cmd_detect.cpp cmd_render.cpp cmd_fill.cpp cmd_candidates.cpp
  cmd_serve.cpp)
target_link_libraries(scanmend PRIVATE scanmend::scanmend CLI11::CLI11 nlohmann_json::nlohmann_json
                                       OpenMP::OpenMP_CXX)
target_compile_options(scanmend PRIVATE -Wall -Wextra)
# `scanmend serve` serves the page embedded from web/ (cmake/web_assets.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/web_assets.cmake)
target_link_libraries(scanmend PRIVATE scanmend_web_assets)
target_compile_definitions(scanmend PRIVATE SCANMEND_VERSION="${PROJECT_VERSION}")
if(SCANMEND_INSTALL)
  install(TARGETS scanmend RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
