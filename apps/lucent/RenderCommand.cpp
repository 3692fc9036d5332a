// lucent render INPUT... -o OUT.{png,pfm}: the transparent image of one or more clouds.
#include <filesystem>
#include <memory>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "RenderOptions.h"
#include "lucent/figures/MapScale.h"
#include "lucent/io/AtomicFile.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/ImageFile.h"
#include "lucent/pipelines/Scene.h"
#include "lucent/pipelines/TiledPrint.h"

namespace lucent::cli {
namespace {

struct RenderArgs {
    std::vector<std::filesystem::path> inputs;
    std::filesystem::path output;
    bool quiet = false, worldFile = false;
    RenderOptionArgs options;
};

int Run(const RenderArgs& a) {
    if (auto ok = io::CheckImageOutput(a.output); !ok) return ReportError(ok.error());
    if (auto ok = io::CheckNotAnInput(a.output, a.inputs); !ok) return ReportError(ok.error());
    if (a.worldFile && io::LowerExtension(a.output) != ".png")
        return ReportError("--world-file: goes beside a .png output (OUT.pgw)");
    auto request = ToRenderRequest(a.options);
    if (!request) return ReportError(request.error());
    if (request->tileSize && io::LowerExtension(a.output) != ".png")
        return ReportError(fmt::format("{}: a print in tiles (--tile-size, or --size beyond 268M pixels) is written as a .png",
                                       a.output.string()));

    auto scene = LoadSceneFor(a.inputs, a.options, *request, a.quiet);
    if (!scene) return ReportError(scene.error());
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
    if (request->tileSize) {
        // A print: rendered tile by tile straight into the PNG (pipelines/TiledPrint.h).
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
        auto tiled = pipelines::RenderTiledPrint(std::move(scene->cloud), *request, a.output, job,
                                                 std::move(scene->inputEnds), checkWorldFile);
        if (!tiled) return ReportError(FlagError(tiled.error()));
        report = tiled->render;
    } else {
        auto result = pipelines::RenderCloud(std::move(scene->cloud), *request, job, std::move(scene->inputEnds));
        if (!result) return ReportError(FlagError(result.error()));
        report = result->report;
        // The world file first: its check (a plan) should fail before an image is written.
        auto text = worldFileOf(report);
        if (!text) return ReportError(text.error());
        worldFile = *text;
        const double dpi = report.resolved.dpi.value_or(0);
        if (auto written = io::WriteImage(result->image, a.output, pipelines::DescribeRender(*request, report), dpi); !written)
            return ReportError(written.error());
    }
    if (a.worldFile) {
        std::filesystem::path pgw = a.output;
        pgw.replace_extension(".pgw");
        auto file = io::AtomicFile::Create(pgw);
        if (!file) return ReportError(file.error());
        if (auto ok = file->Write(worldFile); !ok) return ReportError(ok.error());
        if (auto ok = file->Commit(); !ok) return ReportError(ok.error());
    }
    if (!a.quiet)
        fmt::print(stderr, "lucent: {} points ({} draws over L_R = {}), {}x{}: prepared in {:.2f} s, rendered in {:.2f} s -> {}\n",
                   report.points, report.draws, request->repeat, request->width, request->height,
                   report.secondsPrepare, report.secondsRender, a.output.string());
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
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([&action, args] { action = [args] { return Run(*args); }; });
}

}  // namespace lucent::cli
