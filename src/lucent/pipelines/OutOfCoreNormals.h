#pragma once
// `lucent normals` for a cloud larger than the memory given: the output file is the
// one the in-core estimate writes, byte for byte.
//
// Passes over the input (see OutOfCorePasses.h): count and bounds; the default radius's
// samples and neighbourhoods (when no radius is given); then slabs of the in-core grid's
// cells along the longest axis, each loaded with a halo as deep as the ball reaches and
// indexed in the whole cloud's frame and cell size, so each point's ball, and the order
// its sums are taken in, are the in-core ones; last, the input read once more and written
// with its normals (and curvature) through a streaming PLY writer.
// Memory: 12 bytes per point of normals (16 with curvature) plus one slab's working set.
//
// Scope today: one binary PLY, LAS or LAZ input, ball neighbourhoods (a radius or the
// default one; not --knn), a .ply, .las or .laz output (LAS written with LasStreamWriter).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

// In core or out of core, decided before anything is read (see PlanRenderMemory).
Result<MemoryPlan> PlanNormalsMemory(std::span<const std::filesystem::path> inputs, const std::filesystem::path& output,
                                     const index::NormalOptions& options, std::uint64_t budget, bool force = false);

struct OutOfCoreNormalsSummary {
    index::NormalSummary normals;  // points, zero normals, radius, cell size (no neighbour mean)
    std::size_t droppedPoints = 0;  // with non-finite coordinates
    int slabs = 0, passes = 0;
    std::uint64_t peakAnonymousBytes = 0;
    // Wall seconds of the stages: the count, samples and default radius; the slabs'
    // loading and their estimates; the pass that writes the output.
    double samplingSeconds = 0, loadingSeconds = 0, estimatingSeconds = 0, writingSeconds = 0;
};

Result<OutOfCoreNormalsSummary> EstimateNormalsOutOfCore(const std::filesystem::path& input,
                                                         const std::filesystem::path& output,
                                                         const index::NormalOptions& options,
                                                         const MemoryPlan& plan, const JobControl& job = {});

}  // namespace lucent::pipelines
