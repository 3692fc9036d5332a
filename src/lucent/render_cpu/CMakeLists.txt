add_library(lucent_render_cpu STATIC SplatBuffer.cpp StochasticRenderer.cpp TiledRasterizer.cpp OpacityControl.cpp)
add_library(lucent::render_cpu ALIAS lucent_render_cpu)
target_link_libraries(lucent_render_cpu PUBLIC lucent::core lucent::camera lucent::shading lucent::index
                      PRIVATE OpenMP::OpenMP_CXX lucent_warnings lucent_opt)
