#pragma once
// "Slab = this storey" (the viewer's clip panel): the slab between a floor and the
// ceiling above it, from the horizontal planes `lucent planes` detects.
#include <optional>

#include <Eigen/Core>

#include "lucent/analysis/Orientations.h"
#include "lucent/pipelines/Clipping.h"

namespace lucent::pipelines {

// Of the detected planes across the horizontal direction nearest up, the highest at or
// below `point` (its floor; the lowest plane when the point is below them all) and the
// next one above it (its ceiling): the slab from just under the floor to just under the
// ceiling (a margin of 3% of the storey height each side, for the floor's noise), so a
// plan view from above shows the floor and the walls standing on it. Unset when fewer
// than two such planes were found.
std::optional<ClipSlab> StoreySlab(const analysis::SceneOrientations& orientations, const Eigen::Vector3d& point);

}  // namespace lucent::pipelines
