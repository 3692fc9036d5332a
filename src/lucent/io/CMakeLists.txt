# module io: point cloud files by extension (ReadPointCloud.cpp holds the table), PLY,
# LAS, PCD, PTS/PTX/XYZ, SPBR, image files (PNG, PFM; PNG and JPEG photos), atomic writes.
find_package(liblzf CONFIG REQUIRED)
find_package(pugixml REQUIRED)
find_package(Boost REQUIRED)  # header-only: Boost.CRC for E57 page checksums
add_library(lucent_io STATIC
  AtomicFile.cpp
  ByteSource.cpp
  E57Reader.cpp
  FileDescription.cpp
  FilePaths.cpp
  ImageFile.cpp
  LasExtraBytes.cpp
  LasFileWriter.cpp
  LasReader.cpp
  LasTranscode.cpp
  LasWriter.cpp
  MappedFile.cpp
  PcdReader.cpp
  PfmFile.cpp
  PlyReader.cpp
  PlyWriter.cpp
  PhotoFile.cpp
  PngFile.cpp
  PositionalIo.cpp
  ReadPointCloud.cpp
  SpbrReader.cpp
  TemporaryFile.cpp
  TextReaders.cpp
  laz/ArithmeticModel.cpp
  laz/Byte14V3.cpp
  laz/ByteV2.cpp
  laz/ChunkTable.cpp
  laz/GpsTime11V2.cpp
  laz/GpsTimeCoder.cpp
  laz/IntegerCompressor.cpp
  laz/ItemsV1.cpp
  laz/LaszipVlr.cpp
  laz/LayeredChunkCodec.cpp
  laz/LazChunkReader.cpp
  laz/LazRegistry.cpp
  laz/Point10V2.cpp
  laz/Point14V3.cpp
  laz/PointwiseChunkCodec.cpp
  laz/Rgb12V2.cpp
  laz/RgbCoder.cpp
  laz/Rgb14V3.cpp
  VideoFile.cpp)
add_library(lucent::io ALIAS lucent_io)
lucent_module(lucent_io io)
target_link_libraries(lucent_io PUBLIC lucent::core
  PRIVATE PNG::PNG JPEG::JPEG liblzf::liblzf pugixml::pugixml Boost::headers OpenMP::OpenMP_CXX fmt::fmt lucent_warnings lucent_opt)
