// lucent animate INPUT... -o OUT.mp4 | frame_%04d.png --light-sweep AZ0:AZ1 | --orbit DEG:
// the paper's dynamic shading (a light turned across the scan, Fig. 9) or an orbit of
// the camera, prepared once and rendered frame by frame from the same splat buffer.
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "RenderOptions.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/ImageFile.h"
#include "lucent/io/VideoFile.h"
#include "lucent/pipelines/Animation.h"
#include "lucent/pipelines/Export.h"

namespace lucent::cli {
namespace {

struct AnimateArgs {
    std::vector<std::filesystem::path> inputs;
    std::filesystem::path output;
    std::string lightSweep;
    std::optional<double> orbit;
    int frames = 72;
    double fps = 24;
    bool quiet = false;
    RenderOptionArgs options;
};

// "AZ0:AZ1" in degrees.
Result<std::pair<double, double>> ParseSweep(const std::string& text) {
    const std::size_t colon = text.find(':');
    try {
        std::size_t used0 = 0, used1 = 0;
        if (colon == std::string::npos) throw std::invalid_argument(text);
        const double a = std::stod(text.substr(0, colon), &used0), b = std::stod(text.substr(colon + 1), &used1);
        if (used0 != colon || used1 != text.size() - colon - 1) throw std::invalid_argument(text);
        return std::pair{a, b};
    } catch (const std::exception&) {
        return Fail(fmt::format("--light-sweep: expected AZ0:AZ1 in degrees, e.g. 0:360, got '{}'", text));
    }
}

Result<pipelines::AnimationPath> PathOf(const AnimateArgs& a) {
    pipelines::AnimationPath path;
    path.frames = a.frames;
    if (a.orbit) {
        path.kind = pipelines::AnimationKind::Orbit;
        path.fromDegrees = 0, path.toDegrees = *a.orbit;
    } else {
        auto sweep = ParseSweep(a.lightSweep);
        LUCENT_TRY(sweep);
        path.fromDegrees = sweep->first, path.toDegrees = sweep->second;
    }
    if (auto valid = pipelines::Validate(path); !valid) return Fail(FlagError(valid.error()));
    return path;
}

int Run(const AnimateArgs& a) {
    const bool video = io::IsVideoPath(a.output);
    if (!video) {
        const std::string ext = io::LowerExtension(a.output);
        if (ext != ".png" && ext != ".pfm")
            return ReportError(a.output.string() + ": expected a video (.mp4, .mkv, .mov) or numbered frames "
                                                   "(frame_%04d.png, or .pfm for the linear values)");
        if (auto ok = io::CheckFramePattern(a.output); !ok) return ReportError(ok.error());
    }
    if (auto ok = io::CheckNotAnInput(video ? a.output : io::FramePath(a.output, 0), a.inputs); !ok)
        return ReportError(ok.error());
    auto path = PathOf(a);
    if (!path) return ReportError(path.error());
    auto request = ToRenderRequest(a.options);
    if (!request) return ReportError(request.error());
    if (request->backend != pipelines::Backend::Cpu) return ReportError("animate: renders on the CPU");
    if (request->tileSize) return ReportError("--tile-size: animate renders whole frames (at most 268M pixels each)");

    auto scene = LoadSceneFor(a.inputs, a.options, *request, a.quiet);
    if (!scene) return ReportError(scene.error());
    pipelines::JobControl job;
    job.warn = [](std::string_view w) { Warn(FlagError(w)); };
    job.progress = TerminalProgress(a.quiet);
    if (!a.quiet) job.note = Note;
    auto cloud = pipelines::PrepareCloud(std::move(scene->cloud), *request, job, std::move(scene->inputEnds));
    if (!cloud) return ReportError(FlagError(cloud.error()));
    auto prepared = pipelines::PrepareRender(*cloud, *request, job);
    if (!prepared) return ReportError(FlagError(prepared.error()));
    *cloud = pipelines::PreparedCloud();  // the buffer holds all the frames read

    if (path->kind == pipelines::AnimationKind::LightSweep) {
        const pipelines::AnimationFrame first = pipelines::FrameOf(*prepared, *path, 0);
        const Eigen::Vector3d axis = pipelines::SweepAxis(first.request.light.space, prepared->report.up);
        if (std::abs(first.request.light.direction.normalized().dot(axis)) > 1 - 1e-9)
            Warn("--light-sweep: the light points along the axis it turns about (the up for a world light, the "
                 "screen's vertical for a view light): every frame is the same; give a light off that axis");
    }

    std::optional<io::VideoWriter> writer;
    if (video) {
        auto opened = io::VideoWriter::Open(a.output, request->width, request->height, a.fps);
        if (!opened) return ReportError(opened.error());
        writer = std::move(*opened);
    }
    const auto start = std::chrono::steady_clock::now();
    auto done = pipelines::RenderAnimation(
        *prepared, *path,
        [&](int k, const ImageRGB& image, const pipelines::AnimationFrame& frame) -> Result<void> {
            if (writer) return writer->Write(image);
            return io::WriteImage(image, io::FramePath(a.output, k), pipelines::DescribeRender(frame.request, frame.report));
        },
        job);
    if (!done) return ReportError(FlagError(done.error()));
    if (writer)
        if (auto finished = writer->Finish(); !finished) return ReportError(finished.error());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!a.quiet)
        fmt::print(stderr,
                   "lucent: {} frames {}x{} (L_R = {}, s = {}): prepared once in {:.2f} s, {:.3f} s per frame -> {}\n",
                   path->frames, request->width, request->height, request->repeat, prepared->frame.crossSection,
                   prepared->report.secondsPrepare, seconds / path->frames, a.output.string());
    return 0;
}

}  // namespace

void AddAnimateCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<AnimateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "animate", "Render a light sweep (dynamic shading) or an orbit to a video or numbered PNG frames, preparing once");
    cmd->add_option("inputs", args->inputs, "Point cloud files (rendered together as one scene)")->required();
    cmd->add_option("-o,--output", args->output,
                    "A video (.mp4, .mkv, .mov: H.264 through ffmpeg) or numbered PNG frames (frame_%04d.png), "
                    "each frame's PNG text holding the `lucent render` line that gives it")
        ->required();
    auto* sweep = cmd->add_option("--light-sweep", args->lightSweep,
                                  "Turn the light from azimuth AZ0 to AZ1 degrees (AZ0:AZ1) about the up (world "
                                  "light) or the screen's vertical (view light)");
    auto* orbit = cmd->add_option("--orbit", args->orbit, "Turn the eye DEG degrees about the up through the look-at");
    sweep->excludes(orbit);
    cmd->add_option("--frames", args->frames, "Frames (a whole turn does not repeat its first frame)")->capture_default_str();
    cmd->add_option("--fps", args->fps, "Frames per second of the video")->capture_default_str();
    AddRenderOptions(*cmd, args->options);
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([&action, args] {
        if (args->lightSweep.empty() && !args->orbit)
            throw CLI::ValidationError("animate", "give --light-sweep AZ0:AZ1 or --orbit DEG");
        action = [args] { return Run(*args); };
    });
}

}  // namespace lucent::cli
