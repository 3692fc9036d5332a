find_package(liblzf CONFIG REQUIRED)
lucent_add_test(io
  SOURCES AllocationProbe.cpp AtomicFileTest.cpp ImageFileTest.cpp PlyReaderErrorsTest.cpp PlyReaderTest.cpp
          PlyWriterTest.cpp ReadPointCloudTest.cpp RealDataTest.cpp
          E57ReaderTest.cpp LasReaderTest.cpp PcdReaderTest.cpp SpbrReaderTest.cpp TextReadersTest.cpp
  LIBS lucent::io liblzf::liblzf)
