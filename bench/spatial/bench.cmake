# The 1M-point input shared by the spatial and geometry benchmarks and the Open3D peer script
# (reads dragon.ply, so it needs the PLY reader).
if(NOT TARGET scanmend_io)
  message(STATUS "spatial/geometry benchmarks skipped: scanmend_io is not built")
  return()
endif()
add_library(scanmend_bench_surface STATIC spatial/surface_sample.cpp)
target_include_directories(scanmend_bench_surface PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(scanmend_bench_surface PUBLIC scanmend_io)
target_compile_definitions(scanmend_bench_surface PRIVATE
  SCANMEND_DEFAULT_DATA_DIR="${SCANMEND_DATA_DIR}")

add_executable(bench_write_sample spatial/write_sample.cpp)
target_link_libraries(bench_write_sample PRIVATE scanmend_bench_surface)

scanmend_add_benchmark(spatial_bench
  SOURCES spatial/knn_graph_bench.cpp
  DEPENDS scanmend_spatial scanmend_bench_surface)
