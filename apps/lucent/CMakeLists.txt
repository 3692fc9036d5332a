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
  RenderOnRanks.cpp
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
# The ranks of an MPI job (Ranks.h): over MPI where it was found, else the one process.
if(LUCENT_WITH_MPI)
  target_sources(lucent PRIVATE MpiRanks.cpp)
  target_link_libraries(lucent PRIVATE MPI::MPI_C)
  # mpi.h from C++ would pull in the MPI-2 C++ bindings (libmpi_cxx); the C API is all we use.
  target_compile_definitions(lucent PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
else()
  target_sources(lucent PRIVATE SingleRank.cpp)
endif()
