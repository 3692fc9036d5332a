# The GPU SPBR renderer (OpenGL 3.3 core through libepoxy) and its headless EGL context.
add_library(lucent_render_gpu STATIC PackedSplats.cpp GlRenderer.cpp HeadlessContext.cpp)
add_library(lucent::render_gpu ALIAS lucent_render_gpu)
lucent_module(lucent_render_gpu render_gpu)
target_link_libraries(lucent_render_gpu PUBLIC lucent::spbr
                      PRIVATE PkgConfig::Epoxy OpenMP::OpenMP_CXX lucent_warnings lucent_opt)
