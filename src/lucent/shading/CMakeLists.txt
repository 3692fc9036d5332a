add_library(lucent_shading STATIC Shading.cpp Light.cpp)
add_library(lucent::shading ALIAS lucent_shading)
lucent_module(lucent_shading shading)
target_link_libraries(lucent_shading PUBLIC lucent::core lucent::camera PRIVATE fmt::fmt lucent_warnings lucent_opt)
