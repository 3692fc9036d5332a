// lucent convert: reads one or more clouds (as one scene, at the first file's origin)
// and writes them in the format the output's extension names (.ply, .las, .laz, .spbr).
// A single SPBR input written as SPBR keeps its render directives; a single LAS or LAZ
// written as LAS or LAZ keeps its header, VLRs, EVLRs and records as stored.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "lucent/io/FilePaths.h"
#include "Commands.h"
#include "lucent/io/LasTranscode.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/SpbrReader.h"
#include "lucent/io/TextReaders.h"

namespace lucent::cli {
namespace {

struct ConvertArgs {
    std::vector<std::string> inputs;
    std::string output;
    std::string columns;  // for .xyz/.txt/.csv inputs
    bool ascii = false;
    bool quiet = false;
    bool strict = false;
};

// Reads the inputs as one scene; text inputs use `columns` when it is given.
Result<PointCloud> ReadInputs(const std::vector<std::string>& inputs, const std::string& columns, const io::ReadOptions& options) {
    std::optional<io::TextColumns> layout;
    if (!columns.empty()) {
        auto parsed = io::TextColumns::Parse(columns);
        if (!parsed) return Fail(parsed.error());
        layout = *parsed;
    }
    PointCloud merged;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        const std::string ext = io::LowerExtension(inputs[i]);
        const bool text = ext == ".xyz" || ext == ".txt" || ext == ".csv";
        auto cloud = layout && text ? io::ReadXyzColumns(inputs[i], options, *layout) : io::ReadPointCloud(inputs[i], options);
        if (!cloud) return Fail(cloud.error());
        if (i == 0) merged = std::move(*cloud);
        else merged.Append(*cloud);
    }
    return merged;
}

int RunConvert(const ConvertArgs& args) {
    const std::filesystem::path output(args.output);
    const std::vector<std::filesystem::path> inputs(args.inputs.begin(), args.inputs.end());
    if (auto ok = io::CheckNotAnInput(output, inputs); !ok) return ReportError(ok.error());

    const ProgressFn progress = TerminalProgress(args.quiet);
    io::ReadOptions readOptions;
    readOptions.warn = Warn;
    readOptions.progress = progress;
    readOptions.strict = args.strict;
    io::WriteOptions writeOptions;
    writeOptions.binary = !args.ascii;
    writeOptions.progress = progress;

    const std::string outExt = io::LowerExtension(output);
    if (args.inputs.size() == 1 && outExt == ".spbr" && io::LowerExtension(args.inputs[0]) == ".spbr") {
        auto file = io::ReadSpbrFile(args.inputs[0], readOptions);
        if (!file) return ReportError(file.error());
        if (auto ok = io::WriteSpbrFile(file->cloud, file->settings, output, writeOptions); !ok) return ReportError(ok.error());
        return 0;
    }
    // One LAS/LAZ to LAS/LAZ: the records are copied as stored (lossless, every field).
    const auto lasLike = [](const std::string& ext) { return ext == ".las" || ext == ".laz"; };
    if (args.inputs.size() == 1 && lasLike(outExt) && lasLike(io::LowerExtension(args.inputs[0]))) {
        if (auto ok = io::TranscodeLas(args.inputs[0], output, outExt == ".laz", readOptions, writeOptions); !ok)
            return ReportError(ok.error());
        if (!args.quiet) fmt::print("{}: records copied from {}\n", output.string(), args.inputs[0]);
        return 0;
    }
    auto cloud = ReadInputs(args.inputs, args.columns, readOptions);
    if (!cloud) return ReportError(cloud.error());
    if (!cloud->crs.Empty() && outExt != ".las" && outExt != ".laz")
        Warn(output.string() + ": the coordinate system (" + cloud->crs.Describe() + ") is not kept; only LAS stores it");
    if (auto ok = io::WritePointCloud(*cloud, output, writeOptions); !ok) return ReportError(ok.error());
    if (!args.quiet) fmt::print("{}: {} points\n", output.string(), cloud->Size());
    return 0;
}

}  // namespace

void AddConvertCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<ConvertArgs>();
    CLI::App* cmd = app.add_subcommand("convert", "Convert point clouds between PLY, LAS, LAZ and SPBR binary (by extension)");
    cmd->add_option("inputs", args->inputs, "Point cloud files, merged into one")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--output", args->output, "Output file: .ply, .las, .laz or .spbr")->required();
    cmd->add_option("--columns", args->columns, "Columns of .xyz/.txt/.csv inputs, e.g. x,y,z,r,g,b,i (default: detected)");
    cmd->add_flag("--strict", args->strict, kStrictHelp);
    cmd->add_flag("--ascii", args->ascii, "PLY: write ascii instead of binary_little_endian");
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar or summary");
    cmd->callback([args, &action] { action = [args] { return RunConvert(*args); }; });
}

}  // namespace lucent::cli
