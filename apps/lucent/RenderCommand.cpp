// lucent render INPUT... -o OUT.{png,pfm}: the transparent image of one or more clouds.
#include <algorithm>
#include <cctype>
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
#include "lucent/io/SpbrReader.h"

namespace lucent::cli {
namespace {

struct RenderArgs {
    std::vector<std::filesystem::path> inputs;
    std::filesystem::path output;
    bool quiet = false;
    RenderOptionArgs options;
};

int Run(const RenderArgs& a) {
    namespace fs = std::filesystem;
    const std::string ext = a.output.extension().string();
    if (ext != ".png" && ext != ".pfm") return ReportError(fmt::format("{}: output must end in .png or .pfm", a.output.string()));
    std::error_code ec;
    for (const auto& in : a.inputs)
        if (fs::exists(a.output) && fs::equivalent(in, a.output, ec))
            return ReportError(fmt::format("{}: refusing to write the image over an input", a.output.string()));
    if (auto checked = ToRenderRequest(a.options); !checked) return ReportError(checked.error());

    const ProgressFn progress = TerminalProgress(a.quiet);
    io::ReadOptions readOptions;
    readOptions.warn = [](std::string_view w) { Warn(w); };
    readOptions.progress = progress;
    // Read the inputs one by one: an SPBR file's header carries render settings.
    RenderOptionArgs options = a.options;
    PointCloud cloud;
    bool settingsApplied = false;
    for (const auto& path : a.inputs) {
        std::string inputExt = path.extension().string();
        std::transform(inputExt.begin(), inputExt.end(), inputExt.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
        Result<PointCloud> next = Fail("");
        if (inputExt == ".spbr") {
            auto file = io::ReadSpbrFile(path, readOptions);
            if (!file) return ReportError(file.error());
            if (!settingsApplied) {
                for (const auto& note : ApplySpbrSettings(file->settings, options)) Warn(path.string() + ": " + note);
                if (file->settings.forcedColour) {
                    const auto& c = *file->settings.forcedColour;
                    file->cloud.rgba.assign(file->cloud.Size(), PackRgb(c[0], c[1], c[2]));
                }
                settingsApplied = true;
            }
            next = std::move(file->cloud);
        } else {
            next = io::ReadPointCloud(path, readOptions);
        }
        if (!next) return ReportError(next.error());
        if (cloud.Empty() && !cloud.HasColour()) cloud = std::move(*next);
        else cloud.Append(*next);
    }
    if (cloud.Empty()) return ReportError(fmt::format("{}: no points to render", a.inputs.front().string()));
    auto request = ToRenderRequest(options);
    if (!request) return ReportError(request.error());

    auto result = pipelines::RenderCloud(std::move(cloud), *request, [](std::string_view w) { Warn(w); }, progress);
    if (!result) return ReportError(result.error());
    const auto& report = result->report;
    const Result<void> written = ext == ".png"
                                     ? io::WritePng(result->image, a.output, pipelines::DescribeRender(*request, report))
                                     : io::WritePfm(result->image, a.output);
    if (!written) return ReportError(written.error());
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
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([&action, args] { action = [args] { return Run(*args); }; });
}

}  // namespace lucent::cli
