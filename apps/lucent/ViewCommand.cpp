// lucent view INPUT... [--backend gpu|cpu|auto] [--headless -o OUT.{png,pfm}]: the
// interactive viewer, or its GPU renderer without a window.
#include <filesystem>
#include <memory>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "RenderOptions.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/ImageFile.h"
#include "lucent/pipelines/Scene.h"
#ifdef LUCENT_HAVE_VIEWER
#include "lucent/render_gpu/HeadlessContext.h"
#include "lucent/viewer/Viewer.h"
#endif

namespace lucent::cli {
namespace {

struct ViewArgs {
    std::vector<std::filesystem::path> inputs;
    std::filesystem::path output, viewFile, outputDir = ".", autoScreenshot;
    std::string backend = "auto";
    bool headless = false, quiet = false;
    int autoFrames = 0;
    std::vector<std::string> autoActions;
    RenderOptionArgs options;
};

// Headless: the GPU back end at full L_R, no window, no X server (EGL).
int RunHeadless(const ViewArgs& a, pipelines::Scene scene, pipelines::RenderRequest request) {
    request.backend = pipelines::Backend::Gpu;
    pipelines::JobControl job;
    job.warn = [](std::string_view w) { Warn(FlagError(w)); };
    job.progress = TerminalProgress(a.quiet);
    if (!a.quiet) job.note = Note;
    auto result = pipelines::RenderCloud(std::move(scene.cloud), request, job, std::move(scene.inputEnds));
    if (!result) return ReportError(FlagError(result.error()));
    const auto& report = result->report;
    if (auto written = io::WriteImage(result->image, a.output, pipelines::DescribeRender(request, report)); !written)
        return ReportError(written.error());
    if (!a.quiet)
        fmt::print(stderr, "lucent: {} points ({} draws over L_R = {}), {}x{} on {}: prepared in {:.2f} s, rendered in {:.2f} s -> {}\n",
                   report.points, report.draws, request.repeat, request.width, request.height, report.renderer,
                   report.secondsPrepare, report.secondsRender, a.output.string());
    return 0;
}

int Run(const ViewArgs& a) {
    if (a.headless) {
        if (a.output.empty()) return ReportError("--headless needs -o OUT.png or OUT.pfm");
        if (auto ok = io::CheckImageOutput(a.output); !ok) return ReportError(ok.error());
        if (auto ok = io::CheckNotAnInput(a.output, a.inputs); !ok) return ReportError(ok.error());
    }
#ifndef LUCENT_HAVE_VIEWER
    if (!a.headless)
        return ReportError("this lucent was built without OpenGL (LUCENT_BUILD_VIEWER off): use `lucent render` instead");
#endif
    auto request = ToRenderRequest(a.options);
    if (!request) return ReportError(request.error());
    // A window changes size, and the GL path draws neither: both are `lucent render`'s.
    if (!request->bgImage.empty()) return ReportError("--bg-image: not in the viewer yet; use lucent render");
    if (request->tileSize) return ReportError("--tile-size: a print is rendered by lucent render, not the viewer");
#ifdef LUCENT_HAVE_VIEWER
    // Headless: find out about OpenGL before reading what may be gigabytes of points;
    // RenderCloud then draws in this context.
    std::unique_ptr<render_gpu::HeadlessContext> context;
    if (a.headless) {
        auto created = render_gpu::HeadlessContext::Create();
        if (!created) return ReportError(created.error());
        context = std::move(*created);
    }
#endif
    auto scene = LoadSceneFor(a.inputs, a.options, *request, a.quiet, /*viewer=*/true);
    if (!scene) return ReportError(scene.error());
    if (a.headless) return RunHeadless(a, std::move(*scene), *request);
#ifdef LUCENT_HAVE_VIEWER
    auto backend = viewer::ParseBackend(a.backend);
    if (!backend) return ReportError(backend.error());
    viewer::ViewerOptions options;
    options.backend = *backend;
    options.inputs = a.inputs;
    options.inputEnds = scene->inputEnds;
    options.viewFile = a.viewFile;
    options.outputDir = a.outputDir;
    options.autoFrames = a.autoFrames;
    options.autoScreenshot = a.autoScreenshot;
    options.autoActions = a.autoActions;
    options.progress = TerminalProgress(a.quiet);
    if (options.autoFrames > 0 && options.autoScreenshot.empty()) return ReportError("--auto-frames needs --auto-screenshot");
    const auto shown = viewer::RunViewer(std::move(scene->cloud), *request, options, [](std::string_view line) { fmt::print("{}\n", line); },
                                         [](std::string_view w) { Warn(FlagError(w)); });
    if (!shown) return ReportError(FlagError(shown.error()));
    return 0;
#else
    return 1;
#endif
}

}  // namespace

void AddViewCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<ViewArgs>();
    CLI::App* cmd = app.add_subcommand("view", "Interactive viewer (GPU or CPU SPBR), or --headless GPU rendering to a file");
    cmd->add_option("inputs", args->inputs, "Point cloud files (shown together as one scene)")->required();
    cmd->add_option("--backend", args->backend, "gpu | cpu | auto (cpu when the OpenGL is a software rasterizer)")
        ->capture_default_str();
    cmd->add_flag("--headless", args->headless, "No window: render on the GPU path (EGL) at full L_R and write -o");
    cmd->add_option("-o,--output", args->output, "--headless: output image, .png or .pfm");
    cmd->add_option("--view-file", args->viewFile, "A view saved by the viewer (JSON) to start from");
    cmd->add_option("--output-dir", args->outputDir, "Where screenshots, sweeps and views are written")->capture_default_str();
    cmd->add_option("--auto-frames", args->autoFrames, "Testing: after N frames and convergence, save the window and quit");
    cmd->add_option("--auto-screenshot", args->autoScreenshot, "Testing: the PNG --auto-frames writes");
    cmd->add_option("--auto-actions", args->autoActions,
                    "Testing: panel actions run once converged: pick screenshot screenshot:1 zoom:STEPS sweep save-view load-view copy-command "
                    "timing (orbit 60 frames, then report frame times and time to converge)")
        ->delimiter(',');
    AddRenderOptions(*cmd, args->options);
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([&action, args] { action = [args] { return Run(*args); }; });
}

}  // namespace lucent::cli
