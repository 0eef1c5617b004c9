# Tests of the XYZ, OFF, OBJ and PCD readers, LZF, the format dispatcher and the malformed-input
# corpus (paths relative to tests/).
scanmend_add_test(io_xyz_test SOURCES io/xyz_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_off_test SOURCES io/off_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_obj_test SOURCES io/obj_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_pcd_test SOURCES io/pcd_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_lzf_test SOURCES io/lzf_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_read_point_cloud_test SOURCES io/read_point_cloud_test.cpp DEPENDS scanmend_io)

# One CTest case per file of assets/malformed, listed when the test binary is discovered: the
# glob makes adding or removing a corpus file rebuild the binary, so CTest's list follows.
scanmend_add_test(io_malformed_corpus_test SOURCES io/malformed_corpus_test.cpp DEPENDS scanmend_io)
file(GLOB SCANMEND_MALFORMED_CORPUS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/assets/malformed/*)
set_property(SOURCE io/malformed_corpus_test.cpp APPEND PROPERTY OBJECT_DEPENDS
             ${SCANMEND_MALFORMED_CORPUS})
