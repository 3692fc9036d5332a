# Synthetic scenes (cube, building, plane) sampled like scans; depends only on core.
add_library(lucent_scene STATIC Surface.cpp SurfaceSampler.cpp SceneGenerator.cpp
            CubeScene.cpp BuildingScene.cpp PlaneScene.cpp)
add_library(lucent::scene ALIAS lucent_scene)
lucent_module(lucent_scene scene)
target_link_libraries(lucent_scene PUBLIC lucent::core PRIVATE OpenMP::OpenMP_CXX fmt::fmt lucent_warnings lucent_opt)
