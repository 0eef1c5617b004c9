scanmend_add_module(spatial
  SOURCES spatial/kd_tree.cpp spatial/knn_graph.cpp spatial/spacing.cpp
  DEPENDS scanmend_core nanoflann::nanoflann OpenMP::OpenMP_CXX)
