#pragma once
// `mpirun -np P lucent render`: the render split by subset across the ranks (Ranks.h,
// pipelines/SubsetShares.h). Every rank reads and prepares the whole cloud (the same on
// each: preparation is deterministic), keeps and renders only the points of its even
// share of the L_R subsets, and the integer sums are added on rank 0 (16 bytes per
// pixel from each rank), which resolves them: the image of one process, bit for bit.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::cli {

// Collective. Rank 0 gets the image and the report (draws summed over the ranks); the
// others an empty image. Every rank gets the same outcome: one failing rank fails all.
Result<pipelines::RenderResult> RenderOnRanks(PointCloud cloud, const pipelines::RenderRequest& request,
                                              const pipelines::JobControl& job, std::vector<std::size_t> inputEnds);

// Collective, the same outcome: no rank holds the cloud. Every rank streams the input in
// passes as the out-of-core render does (pipelines::RenderOutOfCoreShare: the count,
// samples, density tile by tile and multiplicities, each rank alike), keeps only the
// points drawn in its share of the subsets and renders them; the sums are added on rank
// 0. Memory per rank: 6 bytes per point, 48 per pixel, and its share's splats (28
// bytes each), in groups where they do not fit `plan`'s budget.
Result<pipelines::RenderResult> RenderStreamedOnRanks(const std::filesystem::path& input,
                                                      const pipelines::RenderRequest& request,
                                                      const pipelines::MemoryPlan& plan, const pipelines::JobControl& job);

}  // namespace lucent::cli
