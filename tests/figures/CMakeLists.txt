lucent_add_test(figures SOURCES MapScaleTest.cpp NamedViewsTest.cpp ScaleBarTest.cpp
                LIBS lucent::figures lucent::pipelines lucent::scene)
