# Renderer benchmarks (paths relative to bench/): the 1M-point dragon sample shared with the
# spatial benchmarks, a 1M-point sphere with normals, PNG encoding.
if(TARGET scanmend_bench_surface)
  scanmend_add_benchmark(render_bench
    SOURCES render/render_bench.cpp
    DEPENDS scanmend_render scanmend_bench_surface)
endif()
