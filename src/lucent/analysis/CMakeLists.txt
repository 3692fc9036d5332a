# What a scan is made of, read from its normals: the dominant surface orientations and
# the planes along them, the up direction, and the lights named after them.
add_library(lucent_analysis STATIC SurfaceSample.cpp NormalClusters.cpp Planes.cpp UpDirection.cpp Orientations.cpp SceneLights.cpp)
add_library(lucent::analysis ALIAS lucent_analysis)
lucent_module(lucent_analysis analysis)
target_link_libraries(lucent_analysis PUBLIC lucent::core lucent::camera PRIVATE lucent::shading OpenMP::OpenMP_CXX fmt::fmt
                      lucent_warnings lucent_opt)
