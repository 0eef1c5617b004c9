# Candidate ranking for one hole on a ~100k-point scan (paper §5.2 + the dense re-ranking).
scanmend_add_benchmark(select_bench SOURCES select/select_bench.cpp DEPENDS scanmend_select)
