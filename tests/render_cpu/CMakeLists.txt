lucent_add_test(render_cpu
  SOURCES StochasticRendererTest.cpp TiledRasterizerTest.cpp PaperTablesTest.cpp
  LIBS lucent::render_cpu OpenMP::OpenMP_CXX)
