scanmend_add_module(align
  SOURCES align/rigid_transform.cpp align/icp_loop.cpp align/icp.cpp align/colored_icp.cpp
          align/initial_alignment.cpp
  DEPENDS scanmend_spatial nanoflann::nanoflann OpenMP::OpenMP_CXX)
