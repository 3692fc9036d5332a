#pragma once
// The distinct parallel planes along one dominant direction: floors at each storey, the
// two faces of each wall, the ground.
//
// Method: the offsets d . p (world units) of the direction's member points are binned at
// a tenth of the sample's voxel side; the five-bin window holding the most weight is a
// plane, grown over the neighbouring bins holding a quarter of its peak bin (a plane a
// degree off the direction spreads its offsets; the empty inside of a wall stops it) up
// to 40 bins; its offset is the weighted mean of its points; the bins within two of it
// are then taken out (so planes never share points), and so on while a window holds
// `minFraction` of the sample.
#include <vector>

#include <Eigen/Core>

#include "lucent/analysis/NormalClusters.h"
#include "lucent/analysis/SurfaceSample.h"

namespace lucent::analysis {

struct Plane {
    double offset = 0;                    // d . p of its points (world), d the signed direction
    double fraction = 0;                  // of the sample's weight (area)
    Eigen::Vector3d extentMin = Eigen::Vector3d::Zero(), extentMax = Eigen::Vector3d::Zero();  // bounds of its points, world
};

struct PlaneOptions {
    double minFraction = 0.01;
    int maxPlanes = 12;
};

// The planes of direction `direction` of `clusters` along the unit `normal` (that
// direction's axis, with the sign the offsets are measured along), sorted by offset.
std::vector<Plane> FindPlanes(const SurfaceSample& sample, const NormalClusters& clusters, int direction,
                              const Eigen::Vector3d& normal, const PlaneOptions& options = {});

}  // namespace lucent::analysis
