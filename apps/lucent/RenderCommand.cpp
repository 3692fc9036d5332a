// lucent render INPUT... -o OUT.{png,pfm}: the transparent image of one or more clouds.
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "Ranks.h"
#include "RenderOnRanks.h"
#include "RenderOptions.h"
#include "lucent/figures/MapScale.h"
#include "lucent/io/AtomicFile.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/ImageFile.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/NormalsFirst.h"
#include "lucent/pipelines/OutOfCoreRender.h"
#include "lucent/pipelines/Scene.h"
#include "lucent/pipelines/TiledPrint.h"

namespace lucent::cli {
namespace {

struct RenderArgs {
    std::vector<std::filesystem::path> inputs;
    std::filesystem::path output;
    bool quiet = false, worldFile = false, outOfCore = false;
    std::string memory;  // --memory SIZE; empty: what the machine has available
    std::filesystem::path temp;  // --temp DIR; empty: beside the output
    RenderOptionArgs options;
};

Result<void> CheckOutputs(const RenderArgs& a) {
    LUCENT_TRY(io::CheckImageOutput(a.output));
    LUCENT_TRY(io::CheckNotAnInput(a.output, a.inputs));
    if (a.worldFile && io::LowerExtension(a.output) != ".png")
        return Fail("--world-file: goes beside a .png output (OUT.pgw)");
    return {};
}

// Under mpirun (Ranks.h) every rank renders its share of the subsets: from the input
// streamed as out of core (RenderStreamedOnRanks) where that render takes the job, else
// from the whole cloud read and prepared on every rank; rank 0 alone prints and writes. Each step that may fail on one
// rank only (files, memory) is agreed on, so all ranks stop together with one message.
int Run(const RenderArgs& a) {
    if (auto ok = Agree(CheckOutputs(a)); !ok) return ReportError(ok.error());
    auto request = ToRenderRequest(a.options);
    if (!request) return ReportError(request.error());
    const Ranks& ranks = ThisProcess();
    if (ranks.mpi && request->threads == 0) request->threads = ThreadsPerRank();
    if (request->tileSize && io::LowerExtension(a.output) != ".png")
        return ReportError(fmt::format("{}: a print in tiles (--tile-size, or --size beyond 268M pixels) is written as a .png",
                                       a.output.string()));

    // In core or out of core, decided before anything large is read. Ranks on one node
    // share its memory.
    auto budgetOrError = MemoryBudget(a.memory, ranks.onNode);
    if (!budgetOrError) return ReportError(budgetOrError.error());
    const std::uint64_t budget = *budgetOrError;
    auto plan = pipelines::PlanRenderMemory(a.inputs, *request, budget, a.outOfCore);
    if (plan) plan->tempFolder = TemporaryFolder(a.temp, a.output);
    // Under mpirun, a job the streamed render takes runs on ranks that never hold the
    // cloud; any other keeps the whole cloud on every rank (and must fit in core).
    const Result<std::string> notStreamed =
        ranks.mpi ? pipelines::StreamedShareScope(a.inputs, *request) : std::string("one process");
    // A file without normals that the ranks can split: its normals first, split across the
    // ranks into a temporary PLY, which they then stream.
    const bool normalsFirst = ranks.mpi && notStreamed && *notStreamed == pipelines::kScopeNormalsInFile && !request->tileSize &&
                              a.inputs.size() == 1 && pipelines::NormalsFirstOnRanks(a.inputs[0], &WorldRanks());
    // One rank holds the cloud as the plain program does, unless it must run out of core.
    const bool streamedOnRanks = ranks.mpi && (ranks.count > 1 || (plan && plan->outOfCore)) && !request->tileSize &&
                                 notStreamed && (notStreamed->empty() || normalsFirst);
    Result<void> planned = !plan          ? Fail(plan.error())
                           : !notStreamed ? Fail(notStreamed.error())
                                          : PlanFitsRanks(plan->outOfCore && !streamedOnRanks, pipelines::Describe(*plan),
                                                          "ranks stream a job that takes " + *notStreamed);
    if (planned && ranks.mpi && request->tileSize)
        planned = Fail("--tile-size: a print in tiles runs as one process (not under mpirun yet)");
    if (auto ok = Agree(planned); !ok) return ReportError(ok.error());
    // Every rank on the same path, or their collective calls would not pair up.
    if (auto ok = AgreeOnFingerprint(std::uint64_t(streamedOnRanks) + std::uint64_t(normalsFirst), true, "the ranks read different clouds"); !ok)
        return ReportError(ok.error());
    const ProgressFn progress = TerminalProgress(a.quiet);
    pipelines::JobControl job;
    job.warn = [](std::string_view w) { Warn(FlagError(w)); };
    job.progress = progress;
    if (!a.quiet) job.note = Note;
    // The world file of a plan, or empty without --world-file; fails for any other view.
    const auto worldFileOf = [&](const pipelines::RenderReport& rendered) -> Result<std::string> {
        if (!a.worldFile) return std::string();
        auto text = figures::WorldFileText(rendered.camera);
        if (!text) return Fail(FlagError(text.error()));
        return *text;
    };
    std::string worldFile;
    pipelines::RenderReport report;
    // The untiled image, with the world file's check (a plan) before it is written.
    const auto writeImage = [&](const pipelines::RenderResult& result) -> Result<void> {
        report = result.report;
        auto text = worldFileOf(report);
        if (!text) return Fail(text.error());
        worldFile = *text;
        return io::WriteImage(result.image, a.output, pipelines::DescribeRender(*request, report),
                              report.resolved.dpi.value_or(0));
    };
    std::optional<pipelines::Scene> scene;
    if (!plan->outOfCore && !streamedOnRanks) {
        auto loaded = LoadSceneFor(a.inputs, a.options, *request, a.quiet);
        if (auto ok = Agree(loaded); !ok) return ReportError(ok.error());
        scene = std::move(*loaded);
    }
    if (streamedOnRanks) {
        if (plan->outOfCore) job.Note(pipelines::Describe(*plan));
        const auto render = [&](const std::filesystem::path& input) { return RenderStreamedOnRanks(input, *request, *plan, job); };
        auto result = normalsFirst ? pipelines::WithNormalsFirstReturning(a.inputs.front(), *request, *plan, job, render, &WorldRanks())
                                   : render(a.inputs.front());
        if (!result) return ReportError(FlagError(result.error()));
        if (auto written = Agree(ranks.Root() ? writeImage(*result) : Result<void>()); !written)
            return ReportError(written.error());
    } else if (request->tileSize) {
        // A print: rendered tile by tile straight into the PNG (pipelines/TiledPrint.h),
        // in core or out of core.
        if (!a.quiet)
            Note(fmt::format("print {}x{} in tiles of {} px (points sized on the preview, longer side 1024 px)",
                             request->width, request->height, *request->tileSize));
        // The world file's check (a plan) runs before the first tile is drawn.
        const auto checkWorldFile = [&](const pipelines::RenderReport& prepared) -> Result<void> {
            auto text = worldFileOf(prepared);
            if (!text) return Fail(text.error());
            worldFile = *text;
            return {};
        };
        if (plan->outOfCore) job.Note(pipelines::Describe(*plan));
        auto tiled = plan->outOfCore
                         ? pipelines::RenderOutOfCoreTiledPrint(a.inputs, *request, *plan, a.output, job, checkWorldFile)
                         : pipelines::RenderTiledPrint(std::move(scene->cloud), *request, a.output, job,
                                                       std::move(scene->inputEnds), checkWorldFile);
        if (!tiled) return ReportError(FlagError(tiled.error()));
        report = tiled->render;
    } else if (plan->outOfCore) {
        job.Note(pipelines::Describe(*plan));
        auto result = pipelines::RenderOutOfCore(a.inputs, *request, *plan, job);
        if (!result) return ReportError(FlagError(result.error()));
        if (auto written = writeImage(*result); !written) return ReportError(written.error());
    } else {
        auto result = ranks.mpi ? RenderOnRanks(std::move(scene->cloud), *request, job, std::move(scene->inputEnds))
                                : pipelines::RenderCloud(std::move(scene->cloud), *request, job, std::move(scene->inputEnds));
        if (!result) return ReportError(FlagError(result.error()));
        if (auto written = Agree(ranks.Root() ? writeImage(*result) : Result<void>()); !written)
            return ReportError(written.error());
    }
    const auto writeWorldFile = [&]() -> Result<void> {
        std::filesystem::path pgw = a.output;
        pgw.replace_extension(".pgw");
        auto file = io::AtomicFile::Create(pgw);
        if (!file) return Fail(file.error());
        LUCENT_TRY(file->Write(worldFile));
        return file->Commit();
    };
    if (a.worldFile)
        if (auto ok = Agree(ranks.Root() ? writeWorldFile() : Result<void>()); !ok) return ReportError(ok.error());
    if (!a.quiet && ranks.Root())
        fmt::print(stderr, "lucent: {} points ({} draws over L_R = {}), {}x{}: prepared in {:.2f} s, rendered in {:.2f} s{} -> {}\n",
                   report.points, report.draws, request->repeat, request->width, request->height,
                   report.secondsPrepare, report.secondsRender,
                   ranks.mpi ? fmt::format(" on {} rank{} ({} thread{} each)", ranks.count, ranks.count == 1 ? "" : "s",
                                           request->threads, request->threads == 1 ? "" : "s")
                             : std::string(),
                   a.output.string());
    return 0;
}

}  // namespace

void AddRenderCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<RenderArgs>();
    CLI::App* cmd = app.add_subcommand("render", "Render point clouds transparently (SPBR) to a PNG or PFM image");
    cmd->add_option("inputs", args->inputs, "Point cloud files (rendered together as one scene)")->required();
    cmd->add_option("-o,--output", args->output, "Output image: .png (8-bit RGB) or .pfm (float, linear)")->required();
    AddRenderOptions(*cmd, args->options);
    cmd->add_flag("--world-file", args->worldFile,
                  "Write OUT.pgw beside the PNG, placing a plan (--ortho --view-from top, Z up) in the CRS's coordinates");
    cmd->add_option("--memory", args->memory,
                    "Memory the render may use (e.g. 8G, 512M; default: what the machine has available, the smaller "
                    "of MemAvailable and the cgroup's limit). A render that would need more runs out of core: the "
                    "file is read in passes and the subsets drawn in groups, with the same image");
    cmd->add_option("--temp", args->temp,
                    "Folder for an out-of-core render's temporary files (the positions, 12 bytes a point, then the "
                    "drawn points, 28 bytes each; default: beside the output). They have no name and go away when "
                    "the render ends, however it ends")
        ->check(CLI::ExistingDirectory);
    cmd->add_flag("--out-of-core", args->outOfCore,
                  "Render out of core whatever the memory estimate (the image is the same; for large files and tests)");
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([&action, args] { action = [args] { return Run(*args); }; });
}

}  // namespace lucent::cli
