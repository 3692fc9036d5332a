add_library(lucent_core STATIC Colourize.cpp PointCloud.cpp RecycledMemory.cpp ScalarType.cpp)
add_library(lucent::core ALIAS lucent_core)
lucent_module(lucent_core core)
target_link_libraries(lucent_core PUBLIC Eigen3::Eigen PRIVATE lucent_warnings lucent_opt OpenMP::OpenMP_CXX)
