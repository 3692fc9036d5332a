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
// generated building (about 66 bytes per point with normals), plus 16 bytes per pixel.
std::uint64_t InCoreRenderBytes(std::uint64_t points, std::uint64_t pixels, bool estimatesNormals);

}  // namespace lucent::pipelines
