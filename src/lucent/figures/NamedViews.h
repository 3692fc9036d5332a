#pragma once
// Named views for a report: a plan (top), its underside (bottom), and four elevations
// square to the scan's dominant walls, so that an orthographic elevation shows a wall
// face-on and a plan has the walls along the image's edges.
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "lucent/analysis/Orientations.h"
#include "lucent/camera/Camera.h"
#include "lucent/core/Result.h"

namespace lucent::figures {

enum class NamedView { Top, Bottom, Front, Back, Left, Right };

Result<NamedView> ParseNamedView(std::string_view text);  // top | bottom | front | back | left | right
const char* Name(NamedView view);

// The horizontal direction the elevations are square to: the most common wall normal
// (orientations' first vertical direction) made exactly horizontal; without walls, the
// world +Y made horizontal (north for a projected CRS), else +X.
Eigen::Vector3d FacadeDirection(const Eigen::Vector3d& up, const analysis::SceneOrientations* orientations);

// The unit direction from the scene toward the eye, and the screen's up hint:
//   front: the eye on the -facade side, looking along +facade, up on screen;
//   back: the opposite; right / left: from +/- (facade x up); top / bottom: from
//   +/- up with the facade direction up on screen (the front elevation's side at the
//   bottom of a plan).
struct ViewDirection {
    Eigen::Vector3d toEye, screenUp;
};
ViewDirection DirectionOf(NamedView view, const Eigen::Vector3d& up, const Eigen::Vector3d& facade);

// The camera of a named view framing the box [lo, hi] (camera::FrameBoundsFrom).
camera::Camera NamedViewCamera(NamedView view, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                               const Eigen::Vector3d& up, const analysis::SceneOrientations* orientations,
                               double fovYDegrees, bool orthographic, int width, int height);

}  // namespace lucent::figures
