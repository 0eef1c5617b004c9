# Candidate ranking for one hole on a ~100k-point scan (paper §5.2 + the dense re-ranking).
scanmend_add_benchmark(select_bench SOURCES select/select_bench.cpp DEPENDS scanmend_select)
# Ball growth over a kNN graph (the selector's hot loop) on points sampled from dragon.ply; the
# sampler comes with the spatial benchmarks.
if(TARGET scanmend_bench_surface)
  scanmend_add_benchmark(region_grow_bench
    SOURCES select/region_grow_bench.cpp
    DEPENDS scanmend_select scanmend_bench_surface)
endif()
