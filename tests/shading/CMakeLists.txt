lucent_add_test(shading SOURCES ShadingTest.cpp LightTest.cpp LIBS lucent::shading)
