# Tests of PLY reading and writing, atomic output and cleaning (paths relative to tests/).
scanmend_add_test(io_clean_test SOURCES io/clean_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_ply_reader_test SOURCES io/ply_reader_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_ply_writer_test SOURCES io/ply_writer_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_ply_malformed_test SOURCES io/ply_malformed_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_ply_real_scan_test SOURCES io/ply_real_scan_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_atomic_file_test SOURCES io/atomic_file_test.cpp DEPENDS scanmend_io)
scanmend_add_test(io_ply_byte_reader_test SOURCES io/ply_byte_reader_test.cpp DEPENDS scanmend_io)
# The cursor is internal to the io module: its header lives in src/.
target_include_directories(io_ply_byte_reader_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
