lucent_add_test(index
  SOURCES NeighbourGridTest.cpp SymmetricEigenTest.cpp NormalEstimationTest.cpp
  LIBS lucent::index)
