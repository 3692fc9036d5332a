# The `lucent` command: a thin front end, one file per subcommand, over the library.
add_executable(lucent
  main.cpp
  CliSupport.cpp
  RenderOptions.cpp
  RenderCommand.cpp
  GenerateCommand.cpp
  NormalsCommand.cpp
  InfoCommand.cpp
  ConvertCommand.cpp
)
target_link_libraries(lucent PRIVATE
  lucent::core
  lucent::io
  lucent::index
  lucent::shading
  lucent::pipelines
  lucent::scene
  CLI11::CLI11 fmt::fmt lucent_warnings lucent_opt)
