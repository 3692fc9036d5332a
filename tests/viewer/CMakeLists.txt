lucent_add_test(viewer
  SOURCES PickingTest.cpp ViewStateTest.cpp
  LIBS lucent::viewer lucent::render_cpu lucent::pipelines)
