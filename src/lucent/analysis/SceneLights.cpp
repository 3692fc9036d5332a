#include "lucent/analysis/SceneLights.h"

#include <charconv>
#include <string>

#include <fmt/core.h>

#include "lucent/shading/Light.h"

namespace lucent::analysis {
namespace {

bool ParseDirectionIndex(std::string_view name, std::size_t& index) {
    if (name.substr(0, 4) != "dir:" || name.size() == 4) return false;
    const std::string_view digits = name.substr(4);
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
    return ec == std::errc() && end == digits.data() + digits.size();
}

}  // namespace

bool SceneLightNeedsOrientations(std::string_view name) {
    return shading::IsSceneLightName(name) && name != "floors" && name != "ceilings";
}

Result<Eigen::Vector3d> ResolveSceneLight(std::string_view name, const SceneOrientations& o,
                                          const camera::Camera& camera) {
    const Eigen::Vector3d up = o.up.normalized();
    if (name == "floors" || name == "top") return up;
    if (name == "ceilings" || name == "bottom") return Eigen::Vector3d(-up);

    const Eigen::Vector3d toEye = camera.eye - camera.lookAt;
    const auto towardEye = [&](Eigen::Vector3d d) -> Eigen::Vector3d { return d.dot(toEye) < 0 ? -d : d; };
    const auto walls = DirectionsOfKind(o, SurfaceKind::Vertical);
    if (name == "walls-1" || name == "walls-2") {
        const std::size_t k = name == "walls-1" ? 0 : 1;
        if (walls.size() <= k)
            return Fail(fmt::format("light: {} needs {} wall direction{}; the scan has {}", name, k + 1, k ? "s" : "",
                                    walls.size()));
        return towardEye(walls[k]->normal);
    }
    if (name == "walls") {
        if (walls.empty()) return Fail("light: walls needs a wall (vertical) direction; the scan has none");
        Eigen::Vector3d sum = towardEye(walls[0]->normal);
        if (walls.size() > 1) sum += towardEye(walls[1]->normal);
        return Eigen::Vector3d(sum.normalized());
    }
    if (name == "roof") {
        const auto slopes = DirectionsOfKind(o, SurfaceKind::Oblique);
        if (slopes.empty()) return Fail("light: roof needs an oblique direction (a roof slope); the scan has none");
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const auto* d : slopes) sum += d->normal;  // each signed toward +up already
        if (!(sum.norm() > 1e-9)) return up;
        return Eigen::Vector3d(sum.normalized());
    }
    std::size_t index = 0;
    if (ParseDirectionIndex(name, index)) {
        if (index >= o.directions.size())
            return Fail(fmt::format("light: {} does not exist; the scan has {} directions (dir:0 to dir:{})", name,
                                    o.directions.size(), o.directions.size() ? o.directions.size() - 1 : 0));
        return o.directions[index].normal;
    }
    return Fail(fmt::format("light: '{}' is not a scene light (floors, ceilings, walls, walls-1, walls-2, roof, dir:N)", name));
}

}  // namespace lucent::analysis
