# module io: point cloud files by extension (ReadPointCloud.cpp holds the table), PLY,
# image files (PNG, PFM), atomic writes.
add_library(lucent_io STATIC
  AtomicFile.cpp
  MappedFile.cpp
  PfmFile.cpp
  PlyReader.cpp
  PlyWriter.cpp
  PngFile.cpp
  ReadPointCloud.cpp)
add_library(lucent::io ALIAS lucent_io)
target_link_libraries(lucent_io PUBLIC lucent::core PRIVATE PNG::PNG lucent_warnings lucent_opt)
