# The `lucent` command: a thin front end, one file per subcommand, over the library.
add_executable(lucent main.cpp CliSupport.cpp NormalsCommand.cpp)
target_link_libraries(lucent PRIVATE lucent::core lucent::io lucent::index CLI11::CLI11 fmt::fmt lucent_warnings lucent_opt)
