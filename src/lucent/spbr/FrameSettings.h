#pragma once
// What one SPBR frame needs, whichever renderer draws it: the camera, the shading, the
// point cross-section s and the seed (FrameSettings), and the float constants the
// splat loops of every back end use (SplatConstants, filled once by MakeSplatConstants:
// the CPU rasterizer reads it, the GL renderer turns it into uniforms, picking uses it).
#include <cstdint>
#include <memory>

#include <Eigen/Core>

#include "lucent/camera/Camera.h"
#include "lucent/core/Image.h"
#include "lucent/shading/Shading.h"
#include "lucent/spbr/SplatBuffer.h"

namespace lucent::spbr {

// A rectangle of the camera's image, in its pixels (x right, y down from the top left).
// A tiled print renders each tile as a window of one camera: every splat is projected
// in the whole image's pixels and only then offset, so a tile holds exactly the pixels
// of the whole image.
struct PixelWindow {
    int x = 0, y = 0, width = 0, height = 0;  // width 0: the whole image
    bool operator==(const PixelWindow&) const = default;
};

struct FrameSettings {
    camera::Camera camera;
    PixelWindow window;       // the part of the camera's image rendered; default all of it
    shading::ShadingParams shading;
    // s, the world-space cross-section of a point (area). A constant of the render, so a
    // point's on-screen size follows its depth: side a = sqrt(s) / (pixel footprint at
    // its depth). See DefaultCrossSection.
    double crossSection = 0;
    std::uint64_t seed = 1;   // draws the k x k splat sizes for fractional a
    int threads = 0;          // 0: all hardware threads
    int maxSplatPx = 64;      // caps the side of points very near the eye (1..255)
    // C_bg per pixel (a photo fitted to the image, pipelines/PhotoBackground.h), the size
    // of the window rendered; null: shading.background everywhere. Shared, not copied,
    // between the frames of one view; the CPU renderer alone draws it.
    std::shared_ptr<const ImageRGB> backgroundImage;

    int Width() const { return window.width > 0 ? window.width : camera.width; }    // of the image rendered
    int Height() const { return window.width > 0 ? window.height : camera.height; }
    bool operator==(const FrameSettings&) const = default;
};

// Per-frame constants of the splat loops, all float.
struct SplatConstants {
    camera::PixelProjection proj;
    Eigen::Vector3f light;  // world, unit, toward the light
    Eigen::Vector3f background;  // 0 with a per-pixel background: splats carry K * C_org and K
    bool perPixelBackground = false;  // FrameSettings::backgroundImage given: sum K per pixel too
    float kd = 1, ka = 0;
    bool shade = true;
    float sideScale = 1;  // perspective: a = sideScale / depth; ortho: a = sideScale
    float nearDepth = 0;  // perspective: points at depth <= nearDepth are not drawn
    int maxSplat = 64;
    int width = 0, height = 0;          // of the window rendered
    int windowX = 0, windowY = 0;       // its corner in the camera's image (proj is the whole image's)
    std::uint64_t seed = 1;
};

// The constants for a frame of `buffer` (its origin, whether it has normals).
SplatConstants MakeSplatConstants(const SplatBuffer& buffer, const FrameSettings& settings);

// One pixel's area at the look-at distance, with its side scaled by pointSizePx.
double DefaultCrossSection(const camera::Camera& camera, double pointSizePx);
// The inverse: the side in pixels at the look-at distance of a point of cross-section s.
double PointSizeOfCrossSection(const camera::Camera& camera, double crossSection);

}  // namespace lucent::spbr
