#pragma once
// How much memory a job may use, and how much the in-core render would take: the
// numbers `--memory` is decided on before anything large is allocated.
//
// Memory means anonymous memory (heap), what runs a machine out: the pages of an input
// file that is read through a mapping are the kernel's cache, not the budget.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "lucent/core/Result.h"

namespace lucent::pipelines {

// "8G", "512M", "1.5G", "300k", "4096" (bytes); binary units (K = 1024). Errors are one line.
Result<std::uint64_t> ParseMemorySize(std::string_view text);
// "1.5 GiB", "300 MiB": for notes.
std::string FormatBytes(std::uint64_t bytes);

// The memory a job may take by default: the smaller of the kernel's MemAvailable and
// what the process's cgroup still allows (memory.max - memory.current, cgroup v2 or
// v1's limit_in_bytes - usage_in_bytes); MemAvailable alone when there is no limit.
std::uint64_t AvailableMemoryBytes();

// The peak resident memory of this process so far (VmHWM) and its anonymous part now
// (RssAnon), from /proc/self/status; 0 where the system does not say.
std::uint64_t PeakResidentBytes();
std::uint64_t AnonymousResidentBytes();

// Points the inputs hold, from their headers where the format has one (LAS, LAZ, PLY),
// else from the file size (about 24 bytes per point of text or records).
std::uint64_t EstimatePointCount(std::span<const std::filesystem::path> inputs);

// The in-core render's peak for `points` at `pixels`: the cloud's columns, the density
// estimate and its grid, the multiplicities and the splat buffer, measured on the
// generated building (about 60 bytes per point with normals), plus 16 bytes per pixel.
std::uint64_t InCoreRenderBytes(std::uint64_t points, std::uint64_t pixels, bool estimatesNormals);
// The in-core peak of `normals` (and of `planes` when it estimates them): the columns
// read (about 28 bytes), the grid and its sort (34), the normals and curvature (16).
std::uint64_t InCoreNormalsBytes(std::uint64_t points);

// What an out-of-core job holds besides its per-point arrays and its working set (the
// blocks being read, 8 MiB of records, the samples and the radius sample's
// neighbourhoods), and the least working set (a slab or a group) worth running with.
inline constexpr std::uint64_t kOutOfCoreFixedBytes = std::uint64_t(32) << 20;
inline constexpr std::uint64_t kOutOfCoreMinimumWorkingBytes = std::uint64_t(1) << 20;

// In core or out of core, decided before anything is read.
struct MemoryPlan {
    std::uint64_t budget = 0;          // bytes of anonymous memory the job may take
    std::uint64_t points = 0;          // in the inputs, from their headers
    std::uint64_t inCoreBytes = 0;     // the in-core job's estimated peak
    std::uint64_t outOfCoreBytes = 0;  // the least the out-of-core job needs
    bool outOfCore = false;
    // Where an out-of-core job may put its temporary files (beside the output, or
    // --temp DIR); empty: it writes none and reads its input again instead.
    std::filesystem::path tempFolder;
};
std::string Describe(const MemoryPlan& plan);

// Out of core when `force` or the in-core estimate exceeds the budget; fails (one line)
// when not even out of core fits, or when it is needed and `outOfScope` (what the
// out-of-core job would need and lacks, see OneStreamableInput) is not empty. `what`
// names the job in the messages: "300000 points at 160x120", "normals of 300000 points".
Result<MemoryPlan> DecideMemoryPlan(MemoryPlan estimate, bool force, const std::string& what,
                                    const std::string& outOfScope);

// "" when the inputs are one file the out-of-core passes read (binary PLY, LAS, LAZ),
// else what they need instead.
std::string OneStreamableInput(std::span<const std::filesystem::path> inputs);
// The same for any number of inputs, each streamable.
std::string StreamableInputs(std::span<const std::filesystem::path> inputs);

}  // namespace lucent::pipelines
