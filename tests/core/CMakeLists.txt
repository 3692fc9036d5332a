lucent_add_test(core SOURCES PointCloudTest.cpp ResultTest.cpp LIBS lucent::core)
