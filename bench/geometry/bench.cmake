# Uses the shared 1M-point input from bench/spatial/bench.cmake (included before this file).
if(TARGET scanmend_bench_surface)
  scanmend_add_benchmark(geometry_bench
    SOURCES geometry/normals_bench.cpp
    DEPENDS scanmend_geometry scanmend_bench_surface)
endif()
