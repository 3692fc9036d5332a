#pragma once
// Step 2 of the paper by name: "set L parallel to the normals of the surfaces to
// highlight". A user thinks "the floors" or "the walls running left to right", not in
// coordinates; these names turn into world light directions from the scan's
// orientations, for the camera of a render:
//   floors    +up: surfaces seen from above lit     ceilings  -up
//   walls-1   the largest vertical direction, walls-2 the second, each signed toward the
//             eye so the faces the camera sees are lit
//   walls     the normalised sum of the two signed wall directions (both families lit,
//             as the paper's Fig. 9b does with a front light)
//   roof      the up-signed mean of the oblique directions (both slopes of a gable)
//   dir:N     direction N of `lucent planes` (0-based), as listed there
//   top, bottom  +up, -up (the world presets, following the chosen up)
#include <string_view>

#include <Eigen/Core>

#include "lucent/analysis/Orientations.h"
#include "lucent/camera/Camera.h"
#include "lucent/core/Result.h"

namespace lucent::analysis {

// Whether resolving `name` needs the orientations (every name but floors, ceilings, top
// and bottom, which need only up). The names are shading::IsSceneLightName's.
bool SceneLightNeedsOrientations(std::string_view name);

// The unit world direction toward the light; fails when the scan lacks what the name
// needs ("light: walls-2 needs a second wall direction; the scan has 1").
Result<Eigen::Vector3d> ResolveSceneLight(std::string_view name, const SceneOrientations& orientations,
                                          const camera::Camera& camera);

}  // namespace lucent::analysis
