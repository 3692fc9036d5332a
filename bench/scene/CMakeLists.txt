add_executable(lucent_scene_bench SceneBench.cpp)
target_link_libraries(lucent_scene_bench PRIVATE lucent::scene benchmark::benchmark lucent_warnings lucent_opt)
