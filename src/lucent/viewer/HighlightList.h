#pragma once
// The panel's "Highlight" list: the paper's Step 2 by name. Rows come from the scan's
// orientations (floors, ceilings, each wall family, both, the roof, every direction and
// every plane along it), each with the fraction of the surface it covers; a click sets
// the light to the row's world direction for the current camera.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lucent/analysis/Orientations.h"
#include "lucent/camera/Camera.h"
#include "lucent/core/Result.h"

namespace lucent::viewer {

struct HighlightRow {
    std::string label;      // "floors", "walls-1", "dir:2 vertical", "plane at 3.000"
    std::string light;      // the scene light name it resolves (shading::IsSceneLightName)
    double fraction = 0;    // of the surface the row covers
    bool plane = false;     // a plane of direction `light` (dir:N), at `offset`
    double offset = 0;
};

// The rows a scan offers: names whose directions it has (walls-2 only with two wall
// families, roof only with a slope), then each direction followed by its planes.
std::vector<HighlightRow> HighlightRows(const analysis::SceneOrientations& orientations);

// The world light direction of a row for a camera: the name's (analysis/SceneLights.h);
// for a plane, its direction signed toward the side of the plane the eye is on, so the
// faces the camera sees are lit.
Result<Eigen::Vector3d> HighlightDirection(const HighlightRow& row, const analysis::SceneOrientations& orientations,
                                           const camera::Camera& camera);

}  // namespace lucent::viewer
