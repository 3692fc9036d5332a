add_library(lucent_camera STATIC Camera.cpp OrbitController.cpp)
add_library(lucent::camera ALIAS lucent_camera)
lucent_module(lucent_camera camera)
target_link_libraries(lucent_camera PUBLIC lucent::core PRIVATE lucent_warnings lucent_opt)
