// lucent view INPUT... [--backend gpu|cpu|auto] [--headless -o OUT.{png,pfm}]: the
// interactive viewer, or its GPU renderer without a window.
#include <chrono>
#include <filesystem>
#include <memory>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "RenderOptions.h"
#include "lucent/io/PfmFile.h"
#include "lucent/io/PngFile.h"
#include "lucent/io/ReadPointCloud.h"
#ifdef LUCENT_HAVE_VIEWER
#include "lucent/render_gpu/GlRenderer.h"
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

#ifdef LUCENT_HAVE_VIEWER
double SecondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Headless: the GPU path at full L_R, no window, no X server (EGL).
int RunHeadless(const ViewArgs& a, const std::unique_ptr<render_gpu::HeadlessContext>& context, PointCloud cloud,
                const pipelines::RenderRequest& request) {
    const std::string ext = a.output.extension().string();
    const ProgressFn progress = TerminalProgress(a.quiet);
    auto prepared = pipelines::PrepareRender(cloud, request, [](std::string_view w) { Warn(w); }, progress);
    if (!prepared) return ReportError(prepared.error());
    cloud = PointCloud();
    const auto start = std::chrono::steady_clock::now();
    auto renderer = render_gpu::GlRenderer::Create(prepared->buffer);
    if (!renderer) return ReportError(renderer.error());
    const double upload = SecondsSince(start);
    const auto renderStart = std::chrono::steady_clock::now();
    const ImageRGB image = (*renderer)->Render(prepared->frame);
    const double render = SecondsSince(renderStart);
    const auto& report = prepared->report;
    const Result<void> written = ext == ".png" ? io::WritePng(image, a.output, pipelines::DescribeRender(request, report))
                                               : io::WritePfm(image, a.output);
    if (!written) return ReportError(written.error());
    if (!a.quiet)
        fmt::print(stderr,
                   "lucent: {} points ({} draws over L_R = {}), {}x{} on {} ({}): prepared in {:.2f} s, uploaded {:.0f} MB "
                   "in {:.2f} s, rendered in {:.2f} s -> {}\n",
                   report.points, report.draws, request.repeat, request.width, request.height,
                   render_gpu::CurrentRenderer(), context->Platform(), report.secondsPrepare,
                   double((*renderer)->PointBytes()) / 1e6, upload, render, a.output.string());
    return 0;
}
#endif

int Run(const ViewArgs& a) {
    if (a.headless) {
        const std::string ext = a.output.extension().string();
        if (a.output.empty()) return ReportError("--headless needs -o OUT.png or OUT.pfm");
        if (ext != ".png" && ext != ".pfm") return ReportError(fmt::format("{}: output must end in .png or .pfm", a.output.string()));
        std::error_code ec;
        for (const auto& in : a.inputs)
            if (std::filesystem::exists(a.output) && std::filesystem::equivalent(in, a.output, ec))
                return ReportError(fmt::format("{}: refusing to write the image over an input", a.output.string()));
    }
#ifndef LUCENT_HAVE_VIEWER
    return ReportError("this lucent was built without OpenGL (LUCENT_BUILD_VIEWER off): use `lucent render` instead");
#else
    auto backend = viewer::ParseBackend(a.backend);
    if (!backend) return ReportError(backend.error());
    auto request = ToRenderRequest(a.options);
    if (!request) return ReportError(request.error());
    // Headless: find out about OpenGL before reading what may be gigabytes of points.
    std::unique_ptr<render_gpu::HeadlessContext> context;
    if (a.headless) {
        auto created = render_gpu::HeadlessContext::Create();
        if (!created) return ReportError(created.error());
        context = std::move(*created);
    }
    io::ReadOptions readOptions;
    readOptions.warn = [](std::string_view w) { Warn(w); };
    readOptions.progress = TerminalProgress(a.quiet);
    auto cloud = io::ReadPointClouds(a.inputs, readOptions);
    if (!cloud) return ReportError(cloud.error());
    if (cloud->Empty()) return ReportError(fmt::format("{}: no points to show", a.inputs.front().string()));
    if (a.headless) return RunHeadless(a, context, std::move(*cloud), *request);

    viewer::ViewerOptions options;
    options.backend = *backend;
    options.inputs = a.inputs;
    options.viewFile = a.viewFile;
    options.outputDir = a.outputDir;
    options.autoFrames = a.autoFrames;
    options.autoScreenshot = a.autoScreenshot;
    options.autoActions = a.autoActions;
    options.progress = TerminalProgress(a.quiet);
    if (options.autoFrames > 0 && options.autoScreenshot.empty()) return ReportError("--auto-frames needs --auto-screenshot");
    const auto shown = viewer::RunViewer(std::move(*cloud), *request, options, [](std::string_view line) { fmt::print("{}\n", line); },
                                         [](std::string_view w) { Warn(w); });
    if (!shown) return ReportError(shown.error());
    return 0;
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
                    "Testing: panel actions run once converged: pick screenshot sweep save-view load-view copy-command "
                    "timing (orbit 60 frames, then report frame times and time to converge)")
        ->delimiter(',');
    AddRenderOptions(*cmd, args->options);
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([&action, args] { action = [args] { return Run(*args); }; });
}

}  // namespace lucent::cli
