# io benchmarks (paths relative to bench/).
scanmend_add_benchmark(read_ply_bench SOURCES io/read_ply_bench.cpp DEPENDS scanmend_io)
