# The non-PLY readers (XYZ, OFF, OBJ, PCD with LZF) and the format dispatcher read_point_cloud
# (paths relative to src/).
set(SCANMEND_IO_FORMAT_SOURCES
  io/lzf.cpp
  io/xyz_reader.cpp
  io/off_reader.cpp
  io/obj_reader.cpp
  io/pcd_reader.cpp
  io/read_point_cloud.cpp)
