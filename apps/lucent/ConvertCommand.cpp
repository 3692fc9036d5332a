// lucent convert: reads one or more clouds (as one scene, at the first file's origin)
// and writes them in the format the output's extension names (.ply, .las, .spbr). A
// single SPBR input written as SPBR keeps its render directives.
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/SpbrReader.h"

namespace lucent::cli {
namespace {

struct ConvertArgs {
    std::vector<std::string> inputs;
    std::string output;
    bool ascii = false;
    bool quiet = false;
};

std::string LowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

int RunConvert(const ConvertArgs& args) {
    const std::filesystem::path output(args.output);
    std::error_code ec;
    if (std::filesystem::exists(output, ec))
        for (const std::string& input : args.inputs)
            if (std::filesystem::equivalent(output, input, ec))
                return ReportError(output.string() + ": output would overwrite the input " + input);

    const ProgressFn progress = TerminalProgress(args.quiet);
    io::ReadOptions readOptions;
    readOptions.warn = Warn;
    readOptions.progress = progress;
    io::WriteOptions writeOptions;
    writeOptions.binary = !args.ascii;
    writeOptions.progress = progress;

    const std::string outExt = LowerExtension(output);
    if (args.inputs.size() == 1 && outExt == ".spbr" && LowerExtension(args.inputs[0]) == ".spbr") {
        auto file = io::ReadSpbrFile(args.inputs[0], readOptions);
        if (!file) return ReportError(file.error());
        if (auto ok = io::WriteSpbrFile(file->cloud, file->settings, output, writeOptions); !ok) return ReportError(ok.error());
        return 0;
    }
    std::vector<std::filesystem::path> paths(args.inputs.begin(), args.inputs.end());
    auto cloud = io::ReadPointClouds(paths, readOptions);
    if (!cloud) return ReportError(cloud.error());
    if (!cloud->crs.Empty() && outExt != ".las")
        Warn(output.string() + ": the coordinate system (" + cloud->crs.Describe() + ") is not kept; only LAS stores it");
    if (auto ok = io::WritePointCloud(*cloud, output, writeOptions); !ok) return ReportError(ok.error());
    if (!args.quiet) fmt::print("{}: {} points\n", output.string(), cloud->Size());
    return 0;
}

}  // namespace

void AddConvertCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<ConvertArgs>();
    CLI::App* cmd = app.add_subcommand("convert", "Convert point clouds between PLY, LAS and SPBR binary (by extension)");
    cmd->add_option("inputs", args->inputs, "Point cloud files, merged into one")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", args->output, "Output file: .ply, .las or .spbr")->required();
    cmd->add_flag("--ascii", args->ascii, "PLY: write ascii instead of binary_little_endian");
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([args, &action] { action = [args] { return RunConvert(*args); }; });
}

}  // namespace lucent::cli
