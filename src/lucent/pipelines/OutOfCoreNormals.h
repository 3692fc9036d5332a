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
// default one; not --knn), a .ply, .las or .laz output (LAS written with LasStreamWriter;
// on MPI ranks, .ply only).
//
// On MPI ranks (`ranks`, SplitsAcrossRanks of the file): each rank counts and samples
// its own records (global ids by a prefix sum; the same samples and radius as one
// process), the positions are shared as a temporary file on each rank, the slabs (about
// four a rank where its memory allows, else the budget's) are dealt out, each rank loads
// only its slabs' points with their halos and estimates them, sends each normal to the
// rank whose records hold its point, and every rank writes its records' part of the
// output at their offsets in rank 0's temporary file, which rank 0 commits.
// Memory a rank: 12 bytes (16 with curvature) per point of its records, plus one slab's
// working set (72 bytes a slab point) and 6 MiB for the normals in flight.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/RankGroup.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

// What the out-of-core estimate needs and the job lacks ("a .ply output"); empty when
// it takes the job.
std::string NormalsOutOfCoreScope(std::span<const std::filesystem::path> inputs, const std::filesystem::path& output,
                                  const index::NormalOptions& options);

// In core or out of core, decided before anything is read (see PlanRenderMemory).
Result<MemoryPlan> PlanNormalsMemory(std::span<const std::filesystem::path> inputs, const std::filesystem::path& output,
                                     const index::NormalOptions& options, std::uint64_t budget, bool force = false);

struct OutOfCoreNormalsSummary {
    index::NormalSummary normals;  // points, zero normals, radius, cell size (no neighbour mean)
    std::size_t droppedPoints = 0;  // with non-finite coordinates
    int slabs = 0, passes = 0;      // passes: this rank's
    int ranks = 1;                  // that did the work
    std::uint64_t peakAnonymousBytes = 0;  // the largest rank's
    // Wall seconds of the stages: the count, samples and default radius; the slabs'
    // loading and their estimates; the pass that writes the output.
    double samplingSeconds = 0, loadingSeconds = 0, estimatingSeconds = 0, writingSeconds = 0;
};

Result<OutOfCoreNormalsSummary> EstimateNormalsOutOfCore(const std::filesystem::path& input,
                                                         const std::filesystem::path& output,
                                                         const index::NormalOptions& options,
                                                         const MemoryPlan& plan, const JobControl& job = {},
                                                         const RankGroup* ranks = nullptr);

}  // namespace lucent::pipelines
