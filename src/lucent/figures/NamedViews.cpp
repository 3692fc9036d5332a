#include "lucent/figures/NamedViews.h"

#include <Eigen/Geometry>
#include <fmt/core.h>

namespace lucent::figures {

namespace {
constexpr NamedView kViews[] = {NamedView::Top,  NamedView::Bottom, NamedView::Front,
                                NamedView::Back, NamedView::Left,   NamedView::Right};
}

const char* Name(NamedView view) {
    switch (view) {
        case NamedView::Top: return "top";
        case NamedView::Bottom: return "bottom";
        case NamedView::Front: return "front";
        case NamedView::Back: return "back";
        case NamedView::Left: return "left";
        case NamedView::Right: return "right";
    }
    return "top";
}

Result<NamedView> ParseNamedView(std::string_view text) {
    for (const NamedView v : kViews)
        if (text == Name(v)) return v;
    return Fail(fmt::format("view_from: expected top, bottom, front, back, left or right, got '{}'", text));
}

Eigen::Vector3d FacadeDirection(const Eigen::Vector3d& upIn, const analysis::SceneOrientations* orientations) {
    const Eigen::Vector3d up = upIn.normalized();
    const auto horizontal = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - v.dot(up) * up); };
    if (orientations)
        for (const auto* wall : analysis::DirectionsOfKind(*orientations, analysis::SurfaceKind::Vertical))
            if (const Eigen::Vector3d h = horizontal(wall->normal); h.norm() > 1e-6) return h.normalized();
    if (const Eigen::Vector3d h = horizontal(Eigen::Vector3d::UnitY()); h.norm() > 1e-6) return h.normalized();
    return horizontal(Eigen::Vector3d::UnitX()).normalized();
}

ViewDirection DirectionOf(NamedView view, const Eigen::Vector3d& upIn, const Eigen::Vector3d& facade) {
    const Eigen::Vector3d up = upIn.normalized();
    const Eigen::Vector3d right = facade.cross(up).normalized();  // screen right of the front elevation
    switch (view) {
        case NamedView::Front: return {-facade, up};
        case NamedView::Back: return {facade, up};
        case NamedView::Right: return {right, up};
        case NamedView::Left: return {-right, up};
        case NamedView::Top: return {up, facade};
        case NamedView::Bottom: return {-up, facade};
    }
    return {up, facade};
}

camera::Camera NamedViewCamera(NamedView view, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                               const Eigen::Vector3d& up, const analysis::SceneOrientations* orientations,
                               double fovYDegrees, bool orthographic, int width, int height) {
    const ViewDirection d = DirectionOf(view, up, FacadeDirection(up, orientations));
    return camera::FrameBoundsFrom(lo, hi, d.toEye, d.screenUp, fovYDegrees, orthographic, width, height);
}

}  // namespace lucent::figures
