#include "lucent/shading/Light.h"

#include <charconv>
#include <span>
#include <string>

#include <fmt/core.h>

namespace lucent::shading {
namespace {

bool ViewPreset(std::string_view name, Eigen::Vector3d& v) {
    if (name == "front") v = {0, 0, 1};
    else if (name == "back") v = {0, 0, -1};
    else if (name == "right") v = {1, 0, 0};
    else if (name == "left") v = {-1, 0, 0};
    else if (name == "top") v = {0, 1, 0};
    else if (name == "bottom") v = {0, -1, 0};
    else return false;
    return true;
}

bool WorldPreset(std::string_view name, const Eigen::Vector3d& up, Eigen::Vector3d& v) {
    if (name == "top") v = up.normalized();
    else if (name == "bottom") v = -up.normalized();
    else if (name == "+x") v = {1, 0, 0};
    else if (name == "-x") v = {-1, 0, 0};
    else if (name == "+y") v = {0, 1, 0};
    else if (name == "-y") v = {0, -1, 0};
    else if (name == "+z") v = {0, 0, 1};
    else if (name == "-z") v = {0, 0, -1};
    else return false;
    return true;
}

bool ParseTriple(std::string_view text, Eigen::Vector3d& v) {
    std::string_view rest = text;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = rest.find(',');
        if ((comma == std::string_view::npos) != (i == 2)) return false;
        const std::string_view item = rest.substr(0, comma);
        auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v[i]);
        if (ec != std::errc() || end != item.data() + item.size() || item.empty()) return false;
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    return true;
}

bool IsDirectionIndex(std::string_view text) {
    if (text.substr(0, 4) != "dir:" || text.size() == 4) return false;
    return text.substr(4).find_first_not_of("0123456789") == std::string_view::npos;
}

}  // namespace

bool IsSceneLightName(std::string_view t) {
    return t == "floors" || t == "ceilings" || t == "walls" || t == "walls-1" || t == "walls-2" || t == "roof" ||
           IsDirectionIndex(t);
}

Result<LightSpace> ParseLightSpace(std::string_view text) {
    if (text == "view") return LightSpace::View;
    if (text == "world") return LightSpace::World;
    return Fail(fmt::format("light_space: expected view or world, got '{}'", text));
}

Result<Light> ParseLight(std::string_view text, LightSpace space, const Eigen::Vector3d& up) {
    Light light;
    light.space = space;
    Eigen::Vector3d v;
    if (IsSceneLightName(text)) {
        light.space = LightSpace::World;
        light.sceneName = std::string(text);
        light.direction = up.normalized();
        return light;
    }
    if (text.find(',') != std::string_view::npos) {
        if (!ParseTriple(text, v)) return Fail(fmt::format("light: expected x,y,z or a preset, got '{}'", text));
        if (!(v.norm() > 0) || !v.allFinite()) return Fail(fmt::format("light: direction '{}' has no length", text));
        light.direction = v.normalized();
        return light;
    }
    if (space == LightSpace::World) {
        if (!WorldPreset(text, up, v))
            return Fail(fmt::format("light: '{}' is not a world-space preset (top, bottom, +x, -x, +y, -y, +z, -z)", text));
        light.direction = v;
        if (text == "top" || text == "bottom") light.sceneName = std::string(text);
        return light;
    }
    // View presets and their sums: "front-left" = normalise(front + left).
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::string_view rest = text;
    while (true) {
        const std::size_t dash = rest.find('-');
        if (!ViewPreset(rest.substr(0, dash), v))
            return Fail(fmt::format(
                "light: '{}' is not a view-space preset (front, back, left, right, top, bottom, or sums like front-left)",
                text));
        sum += v;
        if (dash == std::string_view::npos) break;
        rest = rest.substr(dash + 1);
    }
    if (sum.norm() < 1e-9) return Fail(fmt::format("light: '{}' cancels out to no direction", text));
    light.direction = sum.normalized();
    return light;
}

std::string FormatLight(const Light& light, const Eigen::Vector3d& up) {
    static constexpr const char* kViewNames[] = {"front", "back", "left", "right", "top", "bottom", "front-left",
                                                 "front-right", "front-top", "front-bottom", "back-left", "back-right",
                                                 "top-left", "top-right", "bottom-left", "bottom-right"};
    static constexpr const char* kWorldNames[] = {"top", "bottom", "+x", "-x", "+y", "-y", "+z", "-z"};
    if (!light.sceneName.empty()) return light.sceneName;
    const bool view = light.space == LightSpace::View;
    for (const char* name : view ? std::span<const char* const>(kViewNames) : std::span<const char* const>(kWorldNames))
        if (auto preset = ParseLight(name, light.space, up); preset && preset->direction == light.direction) return name;
    const Eigen::Vector3d& d = light.direction;
    return fmt::format("{:.9g},{:.9g},{:.9g}", d.x(), d.y(), d.z());
}

Eigen::Vector3d WorldLightDirection(const Light& light, const camera::Camera& camera) {
    if (light.space == LightSpace::World) return light.direction.normalized();
    // Columns of worldFromView are the view axes in world space.
    return (camera.ViewFromWorld().transpose() * light.direction).normalized();
}

}  // namespace lucent::shading
