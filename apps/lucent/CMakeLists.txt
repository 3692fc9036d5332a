# The `lucent` command: a thin front end, one file per subcommand, over the library.
add_executable(lucent main.cpp CliSupport.cpp)
target_link_libraries(lucent PRIVATE lucent::core CLI11::CLI11 fmt::fmt lucent_warnings lucent_opt)
