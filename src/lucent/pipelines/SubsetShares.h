#pragma once
// A render split by subset, as MPI ranks run it (apps/lucent/RenderOnRanks.cpp): every
// part prepares the whole cloud identically (PrepareCloud and PrepareRender are
// deterministic), keeps only the points drawn in its own range of subsets, and renders
// that range to integer sums. Sums of disjoint ranges add exactly (spbr/SubsetSums.h),
// so the parts' sums added up resolve to RenderCloud's image bit for bit, whatever the
// number of parts and the order they are added in.
//
// Memory per part: the whole prepared cloud during preparation (as RenderCloud), then
// its share of the splat buffer (28 bytes per point drawn in its range) and 16 bytes per
// pixel of sums.
#include <cstddef>
#include <memory>
#include <vector>

#include "lucent/core/Image.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/spbr/SubsetSums.h"

namespace lucent::pipelines {

// Part `part` of `parts` of the subsets [0, repeat), contiguous and as even as can be:
// the first repeat % parts parts take one subset more. A part beyond repeat is empty
// (begin == end): it renders nothing and its sums are zero.
SubsetShare EvenShare(int repeat, int part, int parts);

struct ShareResult {
    spbr::SubsetSums sums;  // of the share's subsets only
    RenderReport report;    // of the whole render, but storedSplats, draws, bufferBytes: the share's
    // The photo behind the image (bg_image) fitted to it, for the resolve; null without one.
    std::shared_ptr<const ImageRGB> photo;
};

// The zero sums of an empty share: of the request's size, with the weights of a photo
// background where it has one (so that they add to the others').
spbr::SubsetSums EmptySums(const RenderRequest& request);

// PrepareCloud, PrepareRender of the share's points, the share's subsets on the CPU.
// Fails as RenderCloud does, and for the GPU back end (its sums stay on the GPU) and a
// print in tiles (tile_size), which is not split yet. An empty share prepares nothing:
// zero sums and an empty report.
Result<ShareResult> RenderShare(PointCloud cloud, const RenderRequest& request, SubsetShare share,
                                const JobControl& job = {}, std::vector<std::size_t> inputEnds = {});

// The image of every share's sums added up (`total`), with the overlays RenderCloud
// draws: its image, bit for bit. `report`: any share's; `photo`: any share's (sums over a
// photo background hold its weights).
ImageRGB ImageOfShares(const spbr::SubsetSums& total, const RenderRequest& request, const RenderReport& report,
                       const ImageRGB* photo = nullptr);

}  // namespace lucent::pipelines
