scanmend_add_test(spatial_test
  SOURCES spatial/kd_tree_test.cpp spatial/knn_graph_test.cpp spatial/spacing_test.cpp
          spatial/thin_evenly_test.cpp
  DEPENDS scanmend_spatial)
