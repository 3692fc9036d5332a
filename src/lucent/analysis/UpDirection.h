#pragma once
// Which way is up, from the data: scans come Z-up (LAS, most terrestrial scanners),
// Y-up (graphics PLYs, some LAS exports) or Y-down (depth cameras), and a building framed
// on its side is the first thing a new user sees.
//
// Rule (on a sample of at least 1,000 points with normals; fewer keep the convention):
// a candidate is a dominant direction (NormalClusters) holding at least 8% of the
// surface, with another dominant direction perpendicular to it (walls standing on a
// floor: a lone family of planes could be a floor or a wall seen face-on), along which
// the cloud is not flat, and with a plane of at least 2% of the surface in the bottom or
// top 15% of the cloud's extent along it (a ground, a floor, a ceiling). Its score is its
// fraction times sqrt(horizontal size / height) (scenes are wider than tall: rooms,
// buildings, terrain). The best candidate wins when it scores at least 1.5 times the
// next; otherwise the data give no clear answer and the convention of the file is used.
// A winner within 5 degrees of the convention's up is the convention (a sloping ground
// or plinth is likelier than a tilted scan, and georeferenced scans are Z-up exactly);
// else within 2 degrees of a coordinate axis it snaps to that axis (scans are usually
// levelled; axis-aligned scenes then render exactly as they would with --up).
// Its sign: with an end plane at one end only, that end is the ground or floor (the top
// of a scene is open: roof slopes, trees); with planes at both ends (floor and ceiling,
// ground and flat roofs), the convention's sign when the axis lies within 45 degrees of
// the convention's up, else the floor is the end the other points crowd toward
// (furniture stands on floors), by the area-weighted median of the points between them;
// a median within 2% of the middle leaves the convention's sign.
#include <string>

#include <Eigen/Core>

#include "lucent/analysis/NormalClusters.h"
#include "lucent/analysis/SurfaceSample.h"
#include "lucent/core/PointCloud.h"

namespace lucent::analysis {

// The up a file's format implies: +Z, or -Y for a depth camera's organized image.
struct UpConvention {
    Eigen::Vector3d up{0, 0, 1};
    std::string name = "the +Z convention";
};
UpConvention ConventionalUp(const PointCloud& cloud);

struct UpChoice {
    Eigen::Vector3d up{0, 0, 1};  // unit
    std::string reason;           // for "up +Y (auto: REASON; --up to override)"
    bool fromData = false;        // false: the convention
};

UpChoice ChooseUp(const SurfaceSample& sample, const NormalClusters& clusters, const UpConvention& convention);

// v within `degrees` of a coordinate axis: that axis (with v's sign); else v normalised.
Eigen::Vector3d SnapToAxis(const Eigen::Vector3d& v, double degrees = 2);

// "+Y", "-Z" for axes, else "x,y,z" with 4 decimals.
std::string FormatDirection(const Eigen::Vector3d& v);

}  // namespace lucent::analysis
