# The `lucent` command: a thin front end, one file per subcommand, over the library.
add_executable(lucent
  main.cpp
  CliSupport.cpp
  RenderOptions.cpp
  FigureOptions.cpp
  RenderCommand.cpp
  GenerateCommand.cpp
  NormalsCommand.cpp
  InfoCommand.cpp
  ConvertCommand.cpp
  ViewCommand.cpp
  PlanesCommand.cpp
  AnimateCommand.cpp
)
target_link_libraries(lucent PRIVATE
  lucent::core
  lucent::io
  lucent::index
  lucent::shading
  lucent::pipelines
  lucent::scene
  lucent::analysis
  lucent::figures
  nlohmann_json::nlohmann_json
  lucent_version CLI11::CLI11 fmt::fmt lucent_warnings lucent_opt)
if(LUCENT_VIEWER)
  target_link_libraries(lucent PRIVATE lucent::viewer lucent::render_gpu)
  target_compile_definitions(lucent PRIVATE LUCENT_HAVE_VIEWER)
endif()
