// lucent: transparent visualization of scanned point clouds (SPBR with shading as
// opacity control). Each subcommand is registered from its own file.
#include <CLI/CLI.hpp>

#include "CliSupport.h"
#include "Commands.h"
#include "Ranks.h"
#include "lucent/Version.h"

int main(int argc, char** argv) {
    // MPI_Init only when mpirun started this process; finalised on every return below.
    const lucent::cli::RankSession ranks(argc, argv);
    CLI::App app{"Lucent: transparent, depth-correct rendering of scanned point clouds"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("lucent " LUCENT_VERSION_STRING "\n" LUCENT_BUILD_OPTIONS),
                         "Print the version and the build options (viewer, MPI, Python, arch) and exit");
    lucent::cli::Action action;
    // Subcommands register here.
    lucent::cli::AddRenderCommand(app, action);
    lucent::cli::AddGenerateCommand(app, action);
    lucent::cli::AddNormalsCommand(app, action);
    lucent::cli::AddInfoCommand(app, action);
    lucent::cli::AddConvertCommand(app, action);
    lucent::cli::AddViewCommand(app, action);
    lucent::cli::AddPlanesCommand(app, action);
    lucent::cli::AddAnimateCommand(app, action);
    CLI11_PARSE(app, argc, argv);
    // The other commands would run once per rank, each writing the same output.
    if (lucent::cli::ThisProcess().count > 1 && !app.got_subcommand("render") && !app.got_subcommand("normals"))
        return lucent::cli::ReportError("under mpirun only render and normals split their work across ranks: run "
                                        "this command as one process");
    return action ? action() : 0;
}
