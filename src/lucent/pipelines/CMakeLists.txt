add_library(lucent_pipelines STATIC RenderPipeline.cpp)
add_library(lucent::pipelines ALIAS lucent_pipelines)
target_link_libraries(lucent_pipelines PUBLIC lucent::spbr lucent::render_cpu
                      PRIVATE fmt::fmt lucent_warnings lucent_opt)
