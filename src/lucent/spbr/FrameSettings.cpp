#include "lucent/spbr/FrameSettings.h"

#include <algorithm>
#include <cmath>

namespace lucent::spbr {

SplatConstants MakeSplatConstants(const SplatBuffer& buffer, const FrameSettings& s) {
    SplatConstants c;
    c.proj = camera::MakePixelProjection(s.camera, buffer.origin);
    c.light = s.shading.lightWorld.normalized();
    c.perPixelBackground = s.backgroundImage != nullptr;
    // Eq. 6 with a per-pixel C_bg is resolved per pixel from the sums of K * C_org and K.
    c.background = c.perPixelBackground ? Eigen::Vector3f::Zero() : s.shading.background;
    c.kd = s.shading.kd, c.ka = s.shading.ka;
    c.shade = s.shading.enabled && buffer.hasNormals;
    const double side = std::sqrt(std::max(s.crossSection, 0.0));
    c.sideScale = float(s.camera.orthographic ? side * c.proj.pxPerWorld : side * c.proj.focalPx);
    c.nearDepth = float(1e-6 * std::max(s.camera.LookAtDistance(), 1e-30));
    c.maxSplat = std::clamp(s.maxSplatPx, 1, 255);  // the side is 8 bits in the CPU rasterizer
    c.width = s.Width(), c.height = s.Height();
    c.windowX = s.window.x, c.windowY = s.window.y;
    c.seed = s.seed;
    return c;
}

double DefaultCrossSection(const camera::Camera& camera, double pointSizePx) {
    const double side = pointSizePx * camera.PixelFootprintAt(camera.LookAtDistance());
    return side * side;
}

double PointSizeOfCrossSection(const camera::Camera& camera, double crossSection) {
    return std::sqrt(crossSection) / camera.PixelFootprintAt(camera.LookAtDistance());
}

}  // namespace lucent::spbr
