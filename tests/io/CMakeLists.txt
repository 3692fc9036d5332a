lucent_add_test(io
  SOURCES AllocationProbe.cpp AtomicFileTest.cpp ImageFileTest.cpp PlyReaderErrorsTest.cpp PlyReaderTest.cpp
          PlyWriterTest.cpp ReadPointCloudTest.cpp RealDataTest.cpp
  LIBS lucent::io)
