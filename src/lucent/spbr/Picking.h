#pragma once
// Region highlighting by picking (the paper's Step 2 in one click): which surfaces a
// pixel of the transparent image shows, and the normal of each.
//
// A pixel's colour is the average over the L_R subsets of the nearest point in each;
// in a see-through view those nearest points lie on several surfaces (the wall looked
// through, the floor behind it). PickLayers finds, for every subset, the point that won
// the pixel, groups the winners into depth layers, and reports how many subsets each
// layer won (its share of the pixel) with its position and its neighbourhood-averaged
// normal turned toward the eye (Eq. 2).
#include <vector>

#include <Eigen/Core>

#include "lucent/spbr/SplatBuffer.h"
#include "lucent/spbr/FrameSettings.h"

namespace lucent::spbr {

struct PickedLayer {
    int subsetsWon = 0;          // subsets in which this layer is the nearest at the pixel
    double depth = 0;            // mean depth of the winners, world units
    Eigen::Vector3d position;    // mean position of the winners, world coordinates
    Eigen::Vector3d normal;      // unit, eye-facing, averaged over the neighbourhood; zero if no normals
};

struct PickResult {
    std::vector<PickedLayer> layers;  // nearest first
    int mostContributing = -1;        // index into layers; -1: nothing under the pixel
};

// Same projection, splat sizes and subsets as the renderers (a point counts where its k x k
// square covers the pixel). `neighbourRadius` (world units; 0: 8 sqrt(s)) is the radius
// over which normals are averaged. Cost: one pass over the draws, threaded.
// `slackPx` > 0 also counts points whose square comes within that many pixels of the
// pixel (a click on a sparse surface rarely hits a covered pixel exactly).
PickResult PickLayers(const SplatBuffer& buffer, const FrameSettings& frame, int px, int py,
                      double neighbourRadius = 0, int slackPx = 0);

}  // namespace lucent::spbr
