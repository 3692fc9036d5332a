#pragma once
// The dominant orientations of a scan and the planes along each, with the up direction:
// what `lucent planes` prints, what `--up auto` and the named lights (floors, walls-1,
// roof, ...) are read from, and the viewer's Highlight list.
//
// Normals are signed by a fixed rule: horizontal and oblique directions toward +up,
// vertical ones with their largest component positive. Kinds, by the angle to up:
// within `angleDegrees` horizontal (floors, ceilings, ground), within it of 90 degrees
// vertical (walls), else oblique (roof slopes, ramps).
//
// Cost: one pass over the cloud for the sample, then work on at most ~10^6 points.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "lucent/analysis/NormalClusters.h"
#include "lucent/analysis/Planes.h"
#include "lucent/analysis/SurfaceSample.h"
#include "lucent/analysis/UpDirection.h"

namespace lucent::analysis {

enum class SurfaceKind { Horizontal, Vertical, Oblique };
std::string_view Name(SurfaceKind kind);  // "horizontal", "vertical", "oblique"

struct DominantDirection {
    Eigen::Vector3d normal;       // unit, signed by the rule above
    double fraction = 0;          // of the surface (area-weighted) within the angle of it
    SurfaceKind kind = SurfaceKind::Oblique;
    std::vector<Plane> planes;    // by offset along normal
};

struct SceneOrientations {
    Eigen::Vector3d up{0, 0, 1};
    std::string upReason;                      // "given with --up", or ChooseUp's reason
    bool upFromData = false;
    std::vector<DominantDirection> directions;  // by fraction, largest first
    std::size_t samplePoints = 0;
    double angleDegrees = 10;
};

struct OrientationOptions {
    ClusterOptions clusters;
    PlaneOptions planes;
    std::optional<Eigen::Vector3d> givenUp;    // set: up is this (kinds and signs follow it)
    UpConvention convention;                   // when the data give no clear up
};

SceneOrientations AnalyseOrientations(const SurfaceSample& sample, const OrientationOptions& options = {});

// The directions of one kind, in the order of `orientations.directions`.
std::vector<const DominantDirection*> DirectionsOfKind(const SceneOrientations& orientations, SurfaceKind kind);

}  // namespace lucent::analysis
