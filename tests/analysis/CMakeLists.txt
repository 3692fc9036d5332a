lucent_add_test(analysis SOURCES OrientationsTest.cpp SceneLightsTest.cpp
                LIBS lucent::analysis lucent::shading lucent::scene lucent::index fmt::fmt)
