scanmend_add_test(align_test SOURCES align/align_test.cpp DEPENDS scanmend_align OpenMP::OpenMP_CXX)
if(TARGET scanmend_io)
  scanmend_add_test(align_real_scan_test SOURCES align/align_real_scan_test.cpp
    DEPENDS scanmend_align scanmend_io)
endif()
