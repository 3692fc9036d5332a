#pragma once
// Rendering a cloud larger than the memory given (`--memory`), with the in-core image
// bit for bit.
//
// The input is read in passes (io::StreamPointCloud), each keeping only what it needs:
//   1. count the finite points (their global ids), bounds, colour ranges, and the samples
//      the in-core render draws by global id (framing, default radius, surface
//      orientations), drawn for the header's count (again on their own where points were
//      left out as not finite); the positions are kept in a temporary file (12 B/point);
//   2. the points near the radius sample (index::NearQueriesFilter) and a histogram along
//      the longest axis, from the kept positions;
//   3. the density estimate tile by tile, from the kept positions: slabs of cells of the
//      in-core grid (its origin and cell size) with a one-cell halo, grown where a sparse
//      cell's 16 nearest reach further, each cell's estimate taken from its lowest id as
//      in one piece;
//   4. with several groups of subsets, the drawn points' splats to a temporary file
//      (SplatSpill, 28 B per drawn point), or to memory where they fit one group;
//   5. the subsets in groups: each group reads its buckets of splats (or, without a
//      temporary folder, the input again), renders them; the integer sums add exactly
//      (spbr::SubsetSums).
// Memory: 6 bytes per point (area, then multiplicity, by global id; 8 more per kept
// point with a clip) plus 48 per pixel (the total, the renderer's sums and their copy;
// 72 over a photo, its weights and fitted pixels; a print's tile's pixels and two bands
// of rows), plus the working set of one tile or group (its splats, their sort and the
// renderer's binned batch), sized to the budget.
// Temporary files have no name (io::TemporaryFile): nothing is left on any exit.
//
// Colour by intensity or height: the ramp's percentiles from the sample Colourize takes
// (every ColourSampleStep-th id), drawn in pass 1, then each block coloured as it is read
// (ColourizeInRange); by class, each block by its own classes. A clip: the passes see
// the kept points only, numbered as the in-core clipped cloud, drawn by their finite ids
// (8 bytes a kept point). A photo background: its weights summed with the colours, the
// total resolved over it. A print in tiles: every group drawn into each tile's window.
// Several inputs: read one after the other as one scene (LoadScene's), ids continuing.
//
// Scope today: binary PLY, LAS or LAZ inputs with normals, or rendered without shading;
// several inputs only with the same columns, and without --color only where each input
// would take the same default colour. Edges, per-class or per-input opacity and the GPU
// back end are refused with a message saying so; on MPI ranks (RenderOutOfCoreShare
// with a RankGroup) clips, prints and several inputs too.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "lucent/core/Result.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/RankGroup.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/pipelines/SubsetShares.h"
#include "lucent/pipelines/TiledPrint.h"

namespace lucent::pipelines {

// Decides in-core or out-of-core before anything is read (out of core when the
// in-core estimate exceeds the budget, or `force`); fails (one line, before any work)
// when not even the out-of-core render fits, or it is needed and the request or inputs
// are outside its scope.
Result<MemoryPlan> PlanRenderMemory(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                    std::uint64_t budget, bool force = false);

// The inputs render as one scene (LoadScene's): ids continue from one to the next, every
// point at the first input's origin; they must have the same columns.
Result<RenderResult> RenderOutOfCore(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                     const MemoryPlan& plan, const JobControl& job = {});
inline Result<RenderResult> RenderOutOfCore(const std::filesystem::path& input, const RenderRequest& request,
                                            const MemoryPlan& plan, const JobControl& job = {}) {
    return RenderOutOfCore(std::span(&input, 1), request, plan, job);
}

// A print in tiles (tile_size) of a file larger than memory, into `png` as
// RenderTiledPrint writes it, bit for bit: the same passes, then for each tile every
// group of subsets drawn in the tile's window (one group is loaded once and kept; more
// are read again from the temporary file for each tile). One process only.
Result<TiledPrintReport> RenderOutOfCoreTiledPrint(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                                   const MemoryPlan& plan, const std::filesystem::path& png,
                                                   const JobControl& job = {},
                                                   const std::function<Result<void>(const RenderReport&)>& beforeRendering = {});

// Why RenderOutOfCoreShare does not take this job (e.g. "normals in the file"), or empty
// when it does: the out-of-core scope, and a file with normals and no colour rule it
// cannot draw. Reads the file's first block only; fails where the file cannot be opened.
Result<std::string> StreamedShareScope(std::span<const std::filesystem::path> inputs, const RenderRequest& request);
// StreamedShareScope's answer where the job is in scope but for the normals the file lacks
// (a job the ranks may take after estimating them: NormalsFirst.h).
inline constexpr std::string_view kScopeNormalsInFile = "normals in the file";

// The same passes for a share of the subsets (an MPI rank's, pipelines/SubsetShares.h):
// the integer sums of the share's subsets only, and the report (storedSplats, draws and
// bufferBytes the share's). Only the points drawn in the share are kept (in groups
// within the share where they do not fit the plan's budget at once); the shares' sums
// added up resolve to RenderOutOfCore's image, which is the in-core image. An empty
// share (begin == end) reads nothing: zero sums and an empty report.
// With `ranks` (collective; each rank passes its share), the count, bounds, colour
// ranges and samples come from each rank reading 1/P of the records, combined
// (SummariseAndSampleOnRanks), and the positions kept for the density are shared.
Result<ShareResult> RenderOutOfCoreShare(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                         const MemoryPlan& plan, SubsetShare share, const JobControl& job = {},
                                         const RankGroup* ranks = nullptr);

}  // namespace lucent::pipelines
