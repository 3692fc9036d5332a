#pragma once
// The integer sums an SPBR image is made of, over a set of subsets: per pixel, the
// shaded colours the subsets showed (16-bit fixed point, kColourScale) and how many of
// them covered the pixel. Each subset is depth-tested over all of its points, so sums
// of *disjoint* sets of subsets add exactly: a cloud rendered in groups of subsets (out
// of core, or one group per process) gives the image of the whole, bit for bit. Sums of
// overlapping sets do not mean anything, and Add refuses them.
//
// Memory: 16 bytes per pixel, 20 with a per-pixel background (weights).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Image.h"
#include "lucent/core/LargeVector.h"
#include "lucent/core/Result.h"

namespace lucent::spbr {

struct SubsetSums {
    int width = 0, height = 0;
    int repeat = 0;                    // L_R
    std::vector<bool> drawn;           // per subset of [0, L_R): included in these sums
    LargeVector<std::uint32_t> values; // 4 per pixel, row-major from the top: R, G, B, covered
    // Per pixel, the sum of the shown splats' K in 16-bit units, kept only for a per-pixel
    // background (FrameSettings::backgroundImage, whose colours then hold K * C_org): empty otherwise.
    LargeVector<std::uint32_t> weights;

    SubsetSums() = default;
    // Zero sums, no subset drawn; with the weights of a per-pixel background too.
    SubsetSums(int w, int h, int lr, bool perPixelBackground = false);
    int SubsetsDrawn() const;
    // Adds `other` in; fails (and changes nothing) if the image sizes or L_R differ or
    // the two share a subset.
    Result<void> Add(const SubsetSums& other);
};

// The image: per channel (colour sum + background x uncovered subsets) / subsets drawn
// (spbr::ResolveChannel), the background where no subset was drawn. With weights, the
// background is `photo`'s pixel (the sums' size) and the sum of K stands for the coverage.
ImageRGB Resolve(const SubsetSums& sums, const Eigen::Vector3f& background, int threads = 0,
                 const ImageRGB* photo = nullptr);

}  // namespace lucent::spbr
