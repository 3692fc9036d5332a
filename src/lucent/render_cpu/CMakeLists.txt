add_library(lucent_render_cpu STATIC LayerRasterizer.cpp SplatBlock.cpp StochasticRenderer.cpp TiledRasterizer.cpp)
add_library(lucent::render_cpu ALIAS lucent_render_cpu)
lucent_module(lucent_render_cpu render_cpu)
target_link_libraries(lucent_render_cpu PUBLIC lucent::spbr
                      PRIVATE OpenMP::OpenMP_CXX lucent_warnings lucent_opt)
