scanmend_add_benchmark(align_bench SOURCES align/icp_bench.cpp DEPENDS scanmend_align)
