add_library(lucent_core STATIC Colourize.cpp PointCloud.cpp ScalarType.cpp)
add_library(lucent::core ALIAS lucent_core)
target_include_directories(lucent_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(lucent_core PUBLIC Eigen3::Eigen PRIVATE lucent_warnings lucent_opt)
