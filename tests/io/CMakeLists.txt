find_package(liblzf CONFIG REQUIRED)
lucent_add_test(io SOURCES
  LasReaderTest.cpp
  PcdReaderTest.cpp
  TextReadersTest.cpp
  SpbrReaderTest.cpp
  LIBS lucent::io liblzf::liblzf)
