lucent_add_test(viewer
  SOURCES ViewStateTest.cpp FrameEqualityTest.cpp HighlightListTest.cpp
  LIBS lucent::viewer lucent::render_cpu lucent::pipelines lucent::io)

# The whole command under Xvfb (both back ends) and headless; label gpu like the GL tests.
add_test(NAME Viewer.WindowAndHeadlessModeProduceImages
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ViewerWindowTest.sh $<TARGET_FILE:lucent>)
set_tests_properties(Viewer.WindowAndHeadlessModeProduceImages PROPERTIES LABELS gpu SKIP_RETURN_CODE 77 TIMEOUT 300)
