# module io: point cloud files by extension (ReadPointCloud.cpp holds the table), PLY,
# LAS, PCD, PTS/PTX/XYZ, SPBR, image files (PNG, PFM), atomic writes.
find_package(liblzf CONFIG REQUIRED)
add_library(lucent_io STATIC
  AtomicFile.cpp
  LasReader.cpp
  LasWriter.cpp
  MappedFile.cpp
  PcdReader.cpp
  PfmFile.cpp
  PlyReader.cpp
  PlyWriter.cpp
  PngFile.cpp
  ReadPointCloud.cpp
  SpbrReader.cpp
  TextReaders.cpp)
add_library(lucent::io ALIAS lucent_io)
target_link_libraries(lucent_io PUBLIC lucent::core
  PRIVATE PNG::PNG liblzf::liblzf OpenMP::OpenMP_CXX lucent_warnings lucent_opt)
