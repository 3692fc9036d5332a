lucent_add_test(io SOURCES
  LasReaderTest.cpp
  LIBS lucent::io)
