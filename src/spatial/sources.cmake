scanmend_add_module(spatial
  SOURCES spatial/kd_tree.cpp spatial/knn_graph.cpp spatial/spacing.cpp spatial/thin_evenly.cpp
  DEPENDS scanmend_core nanoflann::nanoflann OpenMP::OpenMP_CXX)
