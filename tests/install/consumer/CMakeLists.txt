# Built by tests/install/install_test.sh against an installed Lucent (CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.20)
project(lucent_consumer LANGUAGES CXX)
find_package(Lucent 0.1 REQUIRED)
add_executable(render_plane RenderPlane.cpp)
target_link_libraries(render_plane PRIVATE Lucent::lucent)
