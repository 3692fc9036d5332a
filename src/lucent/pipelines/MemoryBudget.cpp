#include "lucent/pipelines/MemoryBudget.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/core.h>

#include "lucent/io/FilePaths.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/PlyReader.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::pipelines {
namespace {

// The first number in a file (cgroup files hold one), or nullopt ("max", missing).
std::optional<std::uint64_t> ReadNumber(const char* path) {
    std::ifstream in(path);
    std::uint64_t v = 0;
    if (in >> v) return v;
    return std::nullopt;
}

// A "Key:   123 kB" line of /proc/meminfo or /proc/self/status, in bytes.
std::optional<std::uint64_t> ReadKilobytes(const char* path, std::string_view key) {
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, key.size(), key) != 0 || line.size() <= key.size() || line[key.size()] != ':') continue;
        std::istringstream fields(line.substr(key.size() + 1));
        std::uint64_t kb = 0;
        if (fields >> kb) return kb * 1024;
    }
    return std::nullopt;
}

}  // namespace

Result<std::uint64_t> ParseMemorySize(std::string_view text) {
    const auto bad = [&] {
        return Fail(fmt::format("memory: '{}' is not a size (e.g. 8G, 512M, 1.5G: bytes with K, M, G or T, binary units)", text));
    };
    if (text.empty()) return bad();
    std::size_t unitAt = text.size();
    while (unitAt > 0 && std::isalpha(static_cast<unsigned char>(text[unitAt - 1]))) --unitAt;
    std::string unit(text.substr(unitAt));
    std::transform(unit.begin(), unit.end(), unit.begin(), [](unsigned char c) { return char(std::toupper(c)); });
    if (unit.size() == 2 && unit[1] == 'B') unit.pop_back();  // "GB" as "G"
    if (unit == "IB" || (unit.size() == 3 && unit.substr(1) == "IB")) unit = unit.substr(0, unit.size() - 2);  // GiB
    double scale = 1;
    if (unit.empty() || unit == "B") scale = 1;
    else if (unit == "K") scale = 1024.0;
    else if (unit == "M") scale = 1024.0 * 1024;
    else if (unit == "G") scale = 1024.0 * 1024 * 1024;
    else if (unit == "T") scale = 1024.0 * 1024 * 1024 * 1024;
    else return bad();
    double value = 0;
    const std::string number(text.substr(0, unitAt));
    const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (ec != std::errc() || end != number.data() + number.size() || !(value > 0) || !std::isfinite(value)) return bad();
    const double bytes = value * scale;
    if (bytes >= 1.8e19) return bad();
    return std::uint64_t(bytes);
}

std::string FormatBytes(std::uint64_t bytes) {
    const double b = double(bytes);
    if (b >= 1024.0 * 1024 * 1024) return fmt::format("{:.2f} GiB", b / (1024.0 * 1024 * 1024));
    if (b >= 1024.0 * 1024) return fmt::format("{:.0f} MiB", b / (1024.0 * 1024));
    return fmt::format("{:.0f} KiB", b / 1024.0);
}

std::uint64_t AvailableMemoryBytes() {
    std::uint64_t available = ReadKilobytes("/proc/meminfo", "MemAvailable").value_or(std::numeric_limits<std::uint64_t>::max());
    // cgroup v2, then v1. An unlimited v1 group reports a huge limit, which min() ignores.
    std::optional<std::uint64_t> limit = ReadNumber("/sys/fs/cgroup/memory.max");
    std::optional<std::uint64_t> used = ReadNumber("/sys/fs/cgroup/memory.current");
    if (!limit) limit = ReadNumber("/sys/fs/cgroup/memory/memory.limit_in_bytes"), used = ReadNumber("/sys/fs/cgroup/memory/memory.usage_in_bytes");
    if (limit) available = std::min(available, *limit > used.value_or(0) ? *limit - used.value_or(0) : 0);
    return available;
}

std::uint64_t PeakResidentBytes() { return ReadKilobytes("/proc/self/status", "VmHWM").value_or(0); }
std::uint64_t AnonymousResidentBytes() { return ReadKilobytes("/proc/self/status", "RssAnon").value_or(0); }

std::uint64_t EstimatePointCount(std::span<const std::filesystem::path> inputs) {
    std::uint64_t points = 0;
    for (const auto& path : inputs) {
        const std::string ext = io::LowerExtension(path);
        if (ext == ".las" || ext == ".laz") {
            if (auto header = io::ReadLasHeader(path)) {
                points += header->pointCount;
                continue;
            }
        } else if (ext == ".ply") {
            if (auto count = io::ReadPlyVertexCount(path)) {
                points += *count;
                continue;
            }
        }
        std::error_code error;
        const auto size = std::filesystem::file_size(path, error);
        if (!error) points += size / 24;
    }
    return points;
}

std::uint64_t InCoreRenderBytes(std::uint64_t points, std::uint64_t pixels, bool estimatesNormals) {
    // 58.7 bytes per point measured at 100M points with normals at opacity 0.25, 58.2 at
    // natural density (bench/run.sh render-e2e), so 60 with a margin; estimating the
    // normals adds their grid and eigen pass (about 14 more; 80 kept from before the
    // render's peak fell by 8 B/point).
    const double perPoint = estimatesNormals ? 80.0 : 60.0;
    return std::uint64_t(perPoint * double(points)) + 16 * pixels + (std::uint64_t(32) << 20);
}

std::uint64_t InCoreNormalsBytes(std::uint64_t points) { return 80 * points + (std::uint64_t(32) << 20); }

std::string Describe(const MemoryPlan& p) {
    return fmt::format("memory: {} points, in core about {}, out of core at least {}, budget {}: {}", p.points,
                       FormatBytes(p.inCoreBytes), FormatBytes(p.outOfCoreBytes), FormatBytes(p.budget),
                       p.outOfCore ? "out of core" : "in core");
}

Result<MemoryPlan> DecideMemoryPlan(MemoryPlan plan, bool force, const std::string& what, const std::string& outOfScope) {
    plan.outOfCore = force || plan.inCoreBytes > plan.budget;
    if (!plan.outOfCore) return plan;
    if (plan.outOfCoreBytes > plan.budget)
        return Fail(fmt::format("memory: {} need at least {} out of core (about {} in core); --memory is {}", what,
                                FormatBytes(plan.outOfCoreBytes), FormatBytes(plan.inCoreBytes), FormatBytes(plan.budget)));
    if (!outOfScope.empty())
        return Fail(fmt::format("memory: {} need about {} in core, above --memory {}; out of core takes {} today", what,
                                FormatBytes(plan.inCoreBytes), FormatBytes(plan.budget), outOfScope));
    return plan;
}

std::string OneStreamableInput(std::span<const std::filesystem::path> inputs) {
    if (inputs.size() != 1) return "one input file (merge them with lucent convert first)";
    return StreamableInputs(inputs);
}

std::string StreamableInputs(std::span<const std::filesystem::path> inputs) {
    for (const auto& input : inputs)
        if (!io::CanStreamPointCloud(input)) return "a PLY, LAS, LAZ, PTS, XYZ, TXT or CSV input (lucent convert it to .las first)";
    return {};
}

}  // namespace lucent::pipelines
