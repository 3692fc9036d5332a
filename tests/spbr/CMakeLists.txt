lucent_add_test(spbr
  SOURCES SplatBufferTest.cpp OpacityControlTest.cpp PickingTest.cpp PartitionTest.cpp
  LIBS lucent::spbr lucent::render_cpu OpenMP::OpenMP_CXX)
