lucent_add_test(render_cpu
  SOURCES StochasticRendererTest.cpp PaperTablesTest.cpp OpacityControlTest.cpp SplatBufferTest.cpp
  LIBS lucent::render_cpu)
