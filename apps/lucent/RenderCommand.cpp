// lucent render INPUT... -o OUT.{png,pfm}: the transparent image of one or more clouds.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "lucent/io/PfmFile.h"
#include "lucent/io/PngFile.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/shading/Shading.h"

namespace lucent::cli {
namespace {

struct RenderArgs {
    std::vector<std::filesystem::path> inputs;
    std::filesystem::path output;
    std::string size = "1024x1024", bg = "black", lightSpace = "view", light;
    std::string eye, lookAt, up = "0,0,1";
    double opacity = 0.5;
    bool naturalDensity = false;
    bool quiet = false;
    pipelines::RenderRequest request;
};

Result<void> ParseSize(const std::string& text, int& width, int& height) {
    const std::size_t x = text.find('x');
    try {
        std::size_t used = 0;
        if (x == std::string::npos) throw std::invalid_argument(text);
        width = std::stoi(text.substr(0, x), &used);
        if (used != x) throw std::invalid_argument(text);
        height = std::stoi(text.substr(x + 1), &used);
        if (used != text.size() - x - 1) throw std::invalid_argument(text);
    } catch (const std::exception&) {
        return Fail(fmt::format("--size: expected WxH such as 1920x1080, got '{}'", text));
    }
    return {};
}

int Run(RenderArgs& a) {
    pipelines::RenderRequest& r = a.request;
    namespace fs = std::filesystem;
    const std::string ext = a.output.extension().string();
    if (ext != ".png" && ext != ".pfm") return ReportError(fmt::format("{}: output must end in .png or .pfm", a.output.string()));
    std::error_code ec;
    for (const auto& in : a.inputs)
        if (fs::exists(a.output) && fs::equivalent(in, a.output, ec))
            return ReportError(fmt::format("{}: refusing to write the image over an input", a.output.string()));
    if (auto s = ParseSize(a.size, r.width, r.height); !s) return ReportError(s.error());
    auto bg = shading::ParseColour(a.bg);
    if (!bg) return ReportError(bg.error());
    r.background = *bg;
    auto space = shading::ParseLightSpace(a.lightSpace);
    if (!space) return ReportError(space.error());
    r.lightSpace = *space;
    r.light = a.light;
    auto up = ParseVec3(a.up, "--up");
    if (!up) return ReportError(up.error());
    r.up = *up;
    if (!a.eye.empty()) {
        auto v = ParseVec3(a.eye, "--eye");
        if (!v) return ReportError(v.error());
        r.eye = *v;
    }
    if (!a.lookAt.empty()) {
        auto v = ParseVec3(a.lookAt, "--look-at");
        if (!v) return ReportError(v.error());
        r.lookAt = *v;
    }
    if (!a.naturalDensity) r.opacity = a.opacity;
    if (auto v = pipelines::Validate(r); !v) return ReportError(v.error());

    const ProgressFn progress = TerminalProgress(a.quiet);
    io::ReadOptions readOptions;
    readOptions.warn = [](std::string_view w) { Warn(w); };
    readOptions.progress = progress;
    auto cloud = io::ReadPointClouds(a.inputs, readOptions);
    if (!cloud) return ReportError(cloud.error());
    if (cloud->Empty()) return ReportError(fmt::format("{}: no points to render", a.inputs.front().string()));

    auto result = pipelines::RenderCloud(std::move(*cloud), r, [](std::string_view w) { Warn(w); }, progress);
    if (!result) return ReportError(result.error());
    const auto& report = result->report;
    Result<void> written = ext == ".png" ? io::WritePng(result->image, a.output, pipelines::DescribeRender(r, report))
                                         : io::WritePfm(result->image, a.output);
    if (!written) return ReportError(written.error());
    if (!a.quiet)
        fmt::print(stderr, "lucent: {} points ({} draws over L_R = {}), {}x{}: prepared in {:.2f} s, rendered in {:.2f} s -> {}\n",
                   report.points, report.draws, r.repeat, r.width, r.height, report.secondsPrepare,
                   report.secondsRender, a.output.string());
    return 0;
}

}  // namespace

void AddRenderCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<RenderArgs>();
    auto& r = args->request;
    CLI::App* cmd = app.add_subcommand("render", "Render point clouds transparently (SPBR) to a PNG or PFM image");
    cmd->add_option("inputs", args->inputs, "Point cloud files (rendered together as one scene)")->required();
    cmd->add_option("-o,--output", args->output, "Output image: .png (8-bit RGB) or .pfm (float, linear)")->required();
    cmd->add_option("--size", args->size, "Image size WxH")->capture_default_str();
    cmd->add_option("--repeat", r.repeat, "L_R, the number of random subsets averaged")->capture_default_str();
    cmd->add_option("--bg", args->bg, "Background: black | white | #rrggbb | r,g,b (floats in [0,1])")->capture_default_str();
    cmd->add_option("--kd", r.kd, "Diffuse coefficient k_d in [0,1]")->capture_default_str();
    cmd->add_option("--ka", r.ka, "Ambient coefficient k_a in [0,1]")->capture_default_str();
    cmd->add_option("--light", args->light,
                    "Direction toward the light, x,y,z or a preset (view: front back left right top bottom and sums "
                    "like front-left; world: top bottom +x -x +y -y +z -z). Default: front (view), top (world)");
    cmd->add_option("--light-space", args->lightSpace, "view (turns with the camera) or world (fixed to the scene)")
        ->capture_default_str();
    cmd->add_option("--eye", args->eye, "Camera position x,y,z (default: above one corner of the bounds)");
    cmd->add_option("--look-at", args->lookAt, "Point looked at x,y,z (default: centre of the bounds)");
    cmd->add_option("--up", args->up, "World up direction")->capture_default_str();
    cmd->add_option("--fov", r.fovYDegrees, "Vertical field of view in degrees")->capture_default_str();
    cmd->add_flag("--ortho", r.orthographic, "Orthographic projection");
    cmd->add_option("--ortho-height", r.orthoHeight, "Visible height of the orthographic view, world units");
    cmd->add_option("--opacity", args->opacity,
                    "Target opacity in (0,1) of every surface seen face-on (Eq. 1), reached by drawing each point in "
                    "as many subsets as its local density needs")
        ->capture_default_str();
    cmd->add_flag("--natural-density", args->naturalDensity,
                  "No opacity control: each point in one subset, so opacity follows the scan's own density (Eq. 1)");
    cmd->add_option("--point-size", r.pointSizePx, "Side of a point in pixels at the look-at distance")->capture_default_str();
    cmd->add_flag("--no-shading", [&r](std::int64_t) { r.shading = false; }, "Draw every point with its colour (K = 1)");
    cmd->add_option("--seed", r.seed, "Random seed (same seed, same image)")->capture_default_str();
    cmd->add_option("--threads", r.threads, "Threads (0: all)")->capture_default_str();
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([&action, args] { action = [args] { return Run(*args); }; });
}

}  // namespace lucent::cli
