#pragma once
// The dominant directions of a scan's surfaces, found from its unsigned normals: a
// normal and its opposite are one direction (the PCA normal's sign is arbitrary).
//
// Method: the sample's normals are binned on the faces of a cube (1,728 bins over the
// half-sphere, ~3.75 degrees apart); the bin whose angular neighbourhood (within
// `angleDegrees`, either sign) carries the most weight seeds a direction, which is then
// refined to the principal axis of the weighted scatter sum(w n n^T) of the normals within
// the angle of it (three rounds; the scatter does not see signs). Its points are taken
// out and the next direction is sought, up to `maxDirections`, while a direction still
// holds `minFraction` of the weight. A direction found within twice the angle of an
// earlier one (the fringe of a noisy peak) is merged into it.
//
// Deterministic: a function of the sample only, in a fixed order.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lucent/analysis/SurfaceSample.h"

namespace lucent::analysis {

struct ClusterOptions {
    double angleDegrees = 10;    // a normal within this angle of a direction (either sign) belongs to it
    int maxDirections = 6;
    double minFraction = 0.03;   // of the sample's weight
};

struct NormalClusters {
    std::vector<Eigen::Vector3d> axis;   // unit, sign not meaningful; in the order found
    std::vector<double> fraction;        // weight of the members / the sample's weight
    std::vector<std::int8_t> member;     // per sample point: its direction, or -1
    std::vector<std::vector<std::uint32_t>> members;  // per direction: its sample points, ascending
};

NormalClusters ClusterNormals(const SurfaceSample& sample, const ClusterOptions& options = {});

}  // namespace lucent::analysis
