#pragma once
// Rendering a cloud larger than the memory given (`--memory`), with the in-core image
// bit for bit.
//
// The input is read in passes (io::StreamPointCloud), each keeping only what it needs:
//   1. count the finite points (their global ids), bounds, colour ranges;
//   2. the samples the in-core render draws by global id (framing, default radius,
//      surface orientations) and a histogram along the longest axis;
//   3. the points near the radius sample (index::NearQueriesFilter);
//   4. the density estimate tile by tile: slabs of cells of the in-core grid (its origin
//      and cell size) with a one-cell halo, grown where a sparse cell's 16 nearest reach
//      further, each cell's estimate taken from its lowest id as in one piece;
//   5. the subsets in groups: each group keeps the points drawn in its subsets, builds
//      their splat buffer part and renders it; the integer sums add exactly
//      (spbr::SubsetSums).
// Memory: 6 bytes per point (area, then multiplicity, by global id) plus 16 per pixel,
// plus the working set of one tile or group, which is sized to the budget.
//
// Scope today: one input file (binary PLY, LAS or LAZ) with normals, or rendered
// without shading; colour by rgb or uniform grey. Clips, edges, per-class opacity and
// several inputs are refused with a message saying so.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "lucent/core/Result.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

// Decides in-core or out-of-core before anything is read (out of core when the
// in-core estimate exceeds the budget, or `force`); fails (one line, before any work)
// when not even the out-of-core render fits, or it is needed and the request or inputs
// are outside its scope.
Result<MemoryPlan> PlanRenderMemory(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                    std::uint64_t budget, bool force = false);

Result<RenderResult> RenderOutOfCore(const std::filesystem::path& input, const RenderRequest& request,
                                     const MemoryPlan& plan, const JobControl& job = {});

}  // namespace lucent::pipelines
