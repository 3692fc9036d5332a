lucent_add_test(core SOURCES ColourizeTest.cpp PointCloudTest.cpp RandomTest.cpp RecycledMemoryTest.cpp ResultTest.cpp LIBS lucent::core)
