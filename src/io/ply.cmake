# PLY reading and writing, atomic output, and the cleaning every reader shares (paths relative
# to src/).
set(SCANMEND_IO_PLY_SOURCES
  io/atomic_file.cpp
  io/clean.cpp
  io/ply_header.cpp
  io/ply_reader.cpp
  io/ply_writer.cpp)
