scanmend_add_test(core_test SOURCES core/point_cloud_test.cpp core/disjoint_sets_test.cpp DEPENDS scanmend_core)
