// lucent: transparent visualization of scanned point clouds (SPBR with shading as
// opacity control). Each subcommand is registered from its own file.
#include <CLI/CLI.hpp>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "CliSupport.h"
#include "Commands.h"
#include "Ranks.h"
#include "lucent/Version.h"

int main(int argc, char** argv) {
#if defined(__GLIBC__)
    // Blocks of 4 MiB and more are mapped and returned on free, always. glibc's default
    // raises this threshold to the size of each mapped block freed (up to 32 MiB) and then
    // keeps later blocks below it on the heap, so a command's peak memory depended on
    // which buffers ran before it (the same 100M-point cloud read from LAS or LAZ peaked
    // 4 MB apart in the neighbour grid built after the read); fixed, both peak ~17 MB
    // lower. 4 MiB is where LargeVector's recycled blocks start (core/RecycledMemory.h).
    mallopt(M_MMAP_THRESHOLD, 4 << 20);
#endif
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
