// lucent info: what each file holds. Format and version from its header, then the points
// are read for the real count, attributes, bounds and spacing (median distance to the
// nearest other point over a seeded sample of 10000 points).
//
// --json prints one JSON object per file, one per line (JSON Lines), with keys file,
// format, version, points, attributes, bounds_min, bounds_max, origin, crs, spacing, and
// header_points / header_bounds_min / header_bounds_max where the format states them
// (null otherwise).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "lucent/io/FilePaths.h"
#include "Commands.h"
#include "lucent/core/Random.h"
#include "lucent/index/NeighbourGrid.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/io/FileDescription.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/TextReaders.h"

namespace lucent::cli {
namespace {

struct InfoArgs {
    std::vector<std::string> inputs;
    std::string columns;  // for .xyz/.txt/.csv inputs
    bool json = false;
    bool quiet = false;
    bool strict = false;
};

constexpr std::size_t kSpacingSamples = 10000;
constexpr std::uint64_t kSpacingSeed = 1;

// Median nearest-neighbour distance over a seeded sample; nullopt below two points.
std::optional<double> Spacing(const PointCloud& cloud) {
    if (cloud.Size() < 2) return std::nullopt;
    const double cell = index::DefaultRadius(cloud);  // the 20th-neighbour distance: a good cell size
    if (!(cell > 0)) return 0.0;                       // all points coincide
    auto grid = index::NeighbourGrid::Build(cloud, cell);
    if (!grid || grid->IndexedPoints() < 2) return std::nullopt;
    std::vector<double> distances;
    std::vector<index::Neighbour> out;
    const std::size_t n = cloud.Size(), samples = std::min(n, kSpacingSamples);
    for (std::size_t s = 0; s < samples; ++s) {
        const std::size_t i = samples == n ? s : std::size_t(HashIndex(kSpacingSeed, s) % n);
        const Eigen::Vector3f p = cloud.Local(i);
        if (!p.allFinite()) continue;
        grid->KnnQuery(p, 2, out);
        if (out.size() >= 2) distances.push_back(std::sqrt(double(out[1].distanceSquared)));
    }
    if (distances.empty()) return std::nullopt;
    std::nth_element(distances.begin(), distances.begin() + std::ptrdiff_t(distances.size() / 2), distances.end());
    return distances[distances.size() / 2];
}

std::string JsonString(std::string_view s) {
    std::string out = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') out += '\\', out += char(c);
        else if (c == '\n') out += "\\n";
        else if (c < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += char(c);
    }
    return out + "\"";
}

std::string JsonNumber(double v) { return std::isfinite(v) ? fmt::format("{}", v + 0.0) : "null"; }  // + 0.0: no "-0"

std::string JsonVec(const Eigen::Vector3d& v) {
    return "[" + JsonNumber(v.x()) + ", " + JsonNumber(v.y()) + ", " + JsonNumber(v.z()) + "]";
}

std::string TextVec(const Eigen::Vector3d& v) { return fmt::format("({:.3f}, {:.3f}, {:.3f})", v.x(), v.y(), v.z()); }

std::vector<std::string> AttributeNames(const PointCloud& cloud) {
    std::vector<std::string> names;
    if (cloud.HasColour()) names.push_back("rgb");
    if (cloud.HasNormals()) names.push_back("normals");
    for (const auto& a : cloud.attributes) names.push_back(a.name + ":" + std::string(Name(a.Type())));
    return names;
}

int RunInfo(const InfoArgs& args) {
    int status = 0;
    std::optional<io::TextColumns> layout;
    if (!args.columns.empty()) {
        auto parsed = io::TextColumns::Parse(args.columns);
        if (!parsed) return ReportError(parsed.error());
        layout = *parsed;
    }
    for (const std::string& input : args.inputs) {
        const std::filesystem::path path(input);
        auto description = io::DescribeFile(path);
        if (!description) {
            status = ReportError(description.error());
            continue;
        }
        io::ReadOptions options;
        options.warn = Warn;
        options.progress = TerminalProgress(args.quiet);
        options.strict = args.strict;
        const std::string ext = io::LowerExtension(path);
        const bool text = ext == ".xyz" || ext == ".txt" || ext == ".csv";
        auto cloud = layout && text ? io::ReadXyzColumns(path, options, *layout) : io::ReadPointCloud(path, options);
        if (!cloud) {
            status = ReportError(cloud.error());
            continue;
        }
        const Bounds local = ComputeBounds(*cloud);
        const Eigen::Vector3d lo = cloud->origin + local.min.cast<double>(), hi = cloud->origin + local.max.cast<double>();
        const std::optional<double> spacing = Spacing(*cloud);
        const std::string crs = cloud->crs.Describe();
        const std::vector<std::string> attributes = AttributeNames(*cloud);
        const auto& d = *description;
        if (args.json) {
            std::string attributeList;
            for (const auto& a : attributes) attributeList += (attributeList.empty() ? "" : ", ") + JsonString(a);
            fmt::print("{{\"file\": {}, \"format\": {}, \"version\": {}, \"points\": {}, \"attributes\": [{}], "
                       "\"bounds_min\": {}, \"bounds_max\": {}, \"origin\": {}, \"crs\": {}, \"spacing\": {}, "
                       "\"header_points\": {}, \"header_bounds_min\": {}, \"header_bounds_max\": {}, \"compression\": {}}}\n",
                       JsonString(input), JsonString(d.format), JsonString(d.version), cloud->Size(), attributeList,
                       cloud->Empty() ? "null" : JsonVec(lo), cloud->Empty() ? "null" : JsonVec(hi), JsonVec(cloud->origin),
                       crs.empty() ? "null" : JsonString(crs), spacing ? JsonNumber(*spacing) : "null",
                       d.headerPoints ? std::to_string(*d.headerPoints) : "null",
                       d.headerBounds ? JsonVec((*d.headerBounds)[0]) : "null", d.headerBounds ? JsonVec((*d.headerBounds)[1]) : "null",
                       d.compression.empty() ? "null" : JsonString(d.compression));
            continue;
        }
        std::string attributeList;
        for (const auto& a : attributes) attributeList += (attributeList.empty() ? "" : ", ") + a;
        fmt::print("{}\n", input);
        fmt::print("  format:      {} {}\n", d.format, d.version);
        if (!d.compression.empty()) fmt::print("  compression: {}\n", d.compression);
        fmt::print("  points:      {}", cloud->Size());
        if (d.headerPoints && *d.headerPoints != cloud->Size()) fmt::print(" (header: {})", *d.headerPoints);
        fmt::print("\n  attributes:  {}\n", attributeList.empty() ? "none" : attributeList);
        if (!cloud->Empty()) fmt::print("  bounds:      {} .. {}\n", TextVec(lo), TextVec(hi));
        if (d.headerBounds) fmt::print("  header says: {} .. {}\n", TextVec((*d.headerBounds)[0]), TextVec((*d.headerBounds)[1]));
        fmt::print("  origin:      {}\n", TextVec(cloud->origin));
        fmt::print("  crs:         {}\n", crs.empty() ? "unknown" : crs);
        if (spacing) fmt::print("  spacing:     {:.6g} (median nearest-neighbour distance, {} sampled points)\n", *spacing,
                                std::min(cloud->Size(), kSpacingSamples));
    }
    return status;
}

}  // namespace

void AddInfoCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<InfoArgs>();
    CLI::App* cmd = app.add_subcommand("info", "Format, point count, attributes, bounds, coordinate system and spacing of files");
    cmd->add_option("inputs", args->inputs, "Point cloud files")->required()->check(CLI::ExistingFile);
    cmd->add_option("--columns", args->columns, "Columns of .xyz/.txt/.csv inputs, e.g. x,y,z,r,g,b,i (default: detected)");
    cmd->add_flag("--strict", args->strict, kStrictHelp);
    cmd->add_flag("--json", args->json, "One JSON object per file, one per line");
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar");
    cmd->callback([args, &action] { action = [args] { return RunInfo(*args); }; });
}

}  // namespace lucent::cli
