#pragma once
// Where the light comes from: a direction toward the light, in view space (it turns with
// the camera: "front" always lights what faces the viewer) or world space (fixed to the
// scene: "top" lights floors and roofs whatever the viewpoint).
//
// View space: x right, y up, z toward the viewer. View presets: front (0,0,1),
// back (0,0,-1), right, left, top, bottom, and normalised sums joined by '-', such as
// front-left. World presets: top = +up, bottom = -up, and the axes +x -x +y -y +z -z.
// Stable API: Light, LightSpace, ParseLight, ParseLightSpace.
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "lucent/camera/Camera.h"
#include "lucent/core/Result.h"

namespace lucent::shading {

enum class LightSpace { View, World };

struct Light {
    Eigen::Vector3d direction{0, 0, 1};  // unit, toward the light, in `space`
    LightSpace space = LightSpace::View;
    // Non-empty: a world direction named after the scene (top, bottom, floors, ceilings,
    // walls, walls-1, walls-2, roof, dir:N), turned into `direction` for each render from
    // the up it uses and the scan's orientations (analysis/SceneLights.h); until then
    // `direction` holds top/bottom for the up ParseLight was given.
    std::string sceneName;
};

// top, bottom (world space) and the names of analysis/SceneLights.h; dir:N for any N.
bool IsSceneLightName(std::string_view text);

Result<LightSpace> ParseLightSpace(std::string_view text);

// "x,y,z" (normalised; zero is an error), a scene name (a world light whatever `space`
// says; matched before the '-' that joins view presets, so walls-1 is a name), or a
// preset of `space`. `up` is the world up, used by the world presets top and bottom.
Result<Light> ParseLight(std::string_view text, LightSpace space, const Eigen::Vector3d& up);

// The text ParseLight reads back to the same light: the scene name, else the preset's
// name where the direction is a preset of its space (exactly), else x,y,z with 9
// significant digits.
std::string FormatLight(const Light& light, const Eigen::Vector3d& up);

// The light direction in world space for a camera.
Eigen::Vector3d WorldLightDirection(const Light& light, const camera::Camera& camera);

}  // namespace lucent::shading
