// lucent generate cube|building|plane -o OUT.ply: a synthetic scene sampled like a scan.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/PlyWriter.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::cli {
namespace {

struct GenerateArgs {
    std::string scene;
    std::filesystem::path output;
    std::int64_t points = 0;
    double noiseSigmaM = 0.0;
    std::uint64_t seed = 1;
    bool normals = false;
    int threads = 0;
    bool quiet = false;
    const CLI::Option* pointsOption = nullptr;  // given or not: unset means the scene's default
    const CLI::Option* noiseOption = nullptr;
};

int Run(const GenerateArgs& a) {
    auto kind = scene::ParseSceneKind(a.scene);
    if (!kind) return ReportError(kind.error());
    scene::SceneOptions options;
    options.kind = *kind;
    if (a.pointsOption->count() > 0) {
        if (a.points <= 0) return ReportError(fmt::format("--points: must be a positive number of points, got {}", a.points));
        options.points = std::size_t(a.points);
    }
    if (a.noiseOption->count() > 0) {
        if (!(a.noiseSigmaM >= 0.0)) return ReportError(fmt::format("--noise: sigma must be >= 0 metres, got {}", a.noiseSigmaM));
        options.noiseSigmaM = a.noiseSigmaM;
    }
    if (a.threads < 0) return ReportError(fmt::format("--threads: must be 0 (all) or positive, got {}", a.threads));
    options.seed = a.seed;
    options.normals = a.normals;
    options.threads = a.threads;

    const ProgressFn progress = TerminalProgress(a.quiet);
    const auto start = std::chrono::steady_clock::now();
    const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    if (io::LowerExtension(a.output) == ".ply") {
        // Streamed: block by block into the file, never the whole cloud in memory, so a
        // billion points take what one block of two million does.
        // 12 bytes of position, 3 of colour, 1 of part, 12 of normals per point.
        const std::uint64_t bytes = std::uint64_t(scene::PointCount(options)) * (a.normals ? 28 : 16);
        if (auto space = io::CheckFreeSpace(a.output, bytes); !space) return ReportError(space.error());
        std::optional<io::PlyStreamWriter> writer;
        std::size_t blockBytes = 0;
        auto generated = scene::GenerateSceneInBlocks(options, [&](const PointCloud& block) -> Result<void> {
            if (!writer) {
                auto created = io::PlyStreamWriter::Create(block, scene::PointCount(options), a.output);
                if (!created) return Fail(created.error());
                writer.emplace(std::move(*created));
                blockBytes = block.MemoryBytes();
            }
            return writer->Append(block);
        }, progress);
        if (!generated) return ReportError(generated.error());
        if (auto committed = writer->Commit(); !committed) return ReportError(committed.error());
        if (!a.quiet)
            fmt::print(stderr, "lucent: {} points of {} (streamed, {} MB in memory): generated and written in {:.2f} s -> {}\n",
                       scene::PointCount(options), scene::Name(*kind), blockBytes / 1'000'000, seconds(), a.output.string());
        return 0;
    }
    auto cloud = scene::GenerateScene(options, progress);
    if (!cloud) return ReportError(cloud.error());
    const double generatedIn = seconds();
    io::WriteOptions writeOptions;
    writeOptions.progress = progress;
    if (auto written = io::WritePointCloud(*cloud, a.output, writeOptions); !written) return ReportError(written.error());
    if (!a.quiet)
        fmt::print(stderr, "lucent: {} points of {} ({} MB in memory): generated in {:.2f} s, written in {:.2f} s -> {}\n",
                   cloud->Size(), scene::Name(*kind), cloud->MemoryBytes() / 1'000'000, generatedIn,
                   seconds() - generatedIn, a.output.string());
    return 0;
}

}  // namespace

void AddGenerateCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<GenerateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "generate", "Generate a synthetic point cloud: the paper's cube with internal structure, a two-storey "
                    "building sampled like a scan, or a plane");
    cmd->add_option("scene", args->scene, "cube | building | plane")->required();
    cmd->add_option("-o,--output", args->output, "Output point cloud (.ply, streamed block by block, so any count fits in memory; .las, .laz: generated whole), written atomically")->required();
    args->pointsOption = cmd->add_option("--points", args->points,
                                         "Number of points, exactly (default: cube 500000, building 2000000, plane 1000000)");
    args->noiseOption = cmd->add_option("--noise", args->noiseSigmaM,
                                        "Standard deviation in metres of the offset along each normal "
                                        "(default: building 0.005, cube and plane 0)");
    cmd->add_option("--seed", args->seed, "Random seed (same seed, same cloud, whatever --threads)")->capture_default_str();
    cmd->add_flag("--normals", args->normals, "Write the exact surface normals (nx, ny, nz)");
    cmd->add_option("--threads", args->threads, "Threads (0: all)")->capture_default_str();
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([&action, args] { action = [args] { return Run(*args); }; });
}

}  // namespace lucent::cli
