#pragma once
// The viewer's camera moves as plain maths on a Camera (no window, no input library),
// so they can be tested: orbit about the look-at point, pan in the view plane, zoom.
#include "lucent/camera/Camera.h"

namespace lucent::camera {

class OrbitController {
public:
    static constexpr double kRadiansPerPixel = 0.008;  // orbit speed of a mouse drag
    // Pitch stops where |cos(angle between offset and up)| would reach this: past the
    // pole the view would flip over.
    static constexpr double kPoleCosine = 0.995;
    static constexpr double kZoomPerStep = 0.85;        // distance factor per wheel step
    static constexpr double kSteadyDegreesPerStep = 0.5;

    explicit OrbitController(Camera& camera) : camera_(camera) {}

    // A drag of (dx, dy) pixels: yaw about the up hint, pitch about the right axis,
    // keeping the distance to the look-at point.
    void Orbit(double dxPixels, double dyPixels);
    // Moves eye and look-at together in the view plane, by the pixel footprint at the
    // look-at distance times pixelScale (framebuffer pixels per window pixel).
    void Pan(double dxPixels, double dyPixels, double pixelScale);
    // Dolly toward the look-at point (positive steps: closer); orthographic cameras
    // scale orthoHeight instead, since moving the eye would change nothing.
    void Zoom(double wheelSteps);
    // One step of a constant orbit about the up hint (the viewer's timing action).
    void SteadyOrbitStep();

private:
    Camera& camera_;
};

}  // namespace lucent::camera
