scanmend_add_benchmark(fill_bench SOURCES fill/laplace_bench.cpp DEPENDS scanmend_fill)
include(${CMAKE_CURRENT_LIST_DIR}/pipeline.cmake OPTIONAL)
