lucent_add_test(scene SOURCES SceneGeneratorTest.cpp SurfaceSamplerTest.cpp LIBS lucent::scene)
