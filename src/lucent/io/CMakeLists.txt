# module io: readers and writers by file extension (ReadPointCloud.cpp holds the table).
find_package(liblzf CONFIG REQUIRED)
add_library(lucent_io STATIC
  MappedFile.cpp
  LasReader.cpp LasWriter.cpp
  PcdReader.cpp
  TextReaders.cpp
  SpbrReader.cpp)
add_library(lucent::io ALIAS lucent_io)
target_link_libraries(lucent_io PUBLIC lucent::core PRIVATE liblzf::liblzf OpenMP::OpenMP_CXX lucent_warnings lucent_opt)
