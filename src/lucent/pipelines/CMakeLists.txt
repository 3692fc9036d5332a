add_library(lucent_pipelines STATIC RenderPipeline.cpp)
add_library(lucent::pipelines ALIAS lucent_pipelines)
target_link_libraries(lucent_pipelines PUBLIC lucent::core lucent::camera lucent::shading lucent::render_cpu lucent::index
                      PRIVATE fmt::fmt lucent_warnings lucent_opt)
