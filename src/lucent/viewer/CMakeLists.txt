# The interactive viewer: GLFW window, Dear ImGui panel (Debian's libimgui-dev, whose
# GLFW and OpenGL 3 backends are built into libimgui.a), both renderers.
add_library(lucent_viewer STATIC Viewer.cpp ViewerPanel.cpp ClipPanel.cpp HighlightList.cpp RenderBackend.cpp ViewState.cpp)
add_library(lucent::viewer ALIAS lucent_viewer)
lucent_module(lucent_viewer viewer)
target_link_libraries(lucent_viewer PUBLIC lucent::core lucent::camera lucent::analysis lucent::pipelines lucent::render_cpu
                      PRIVATE lucent::render_gpu lucent::io PkgConfig::Epoxy PkgConfig::Imgui glfw
                              nlohmann_json::nlohmann_json fmt::fmt OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS}
                              lucent_warnings lucent_opt)
