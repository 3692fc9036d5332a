add_library(lucent_render_cpu STATIC SplatBuffer.cpp StochasticRenderer.cpp OpacityControl.cpp)
add_library(lucent::render_cpu ALIAS lucent_render_cpu)
target_link_libraries(lucent_render_cpu PUBLIC lucent::core lucent::camera lucent::shading
                      PRIVATE OpenMP::OpenMP_CXX nanoflann::nanoflann lucent_warnings lucent_opt)
