add_executable(scanmend
  main.cpp session.cpp terminal_progress.cpp
  cmd_info.cpp cmd_convert.cpp cmd_normals.cpp cmd_detect.cpp cmd_render.cpp cmd_fill.cpp cmd_candidates.cpp)
target_link_libraries(scanmend PRIVATE scanmend::scanmend CLI11::CLI11 nlohmann_json::nlohmann_json
                                       OpenMP::OpenMP_CXX)
target_compile_options(scanmend PRIVATE -Wall -Wextra)
target_compile_definitions(scanmend PRIVATE SCANMEND_VERSION="${PROJECT_VERSION}")
if(SCANMEND_INSTALL)
  install(TARGETS scanmend RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
