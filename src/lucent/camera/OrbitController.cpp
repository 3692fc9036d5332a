#include "lucent/camera/OrbitController.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace lucent::camera {

void OrbitController::Orbit(double dxPixels, double dyPixels) {
    const Eigen::Vector3d up = camera_.up.normalized();
    const Eigen::Vector3d offset = camera_.eye - camera_.lookAt;
    const Eigen::AngleAxisd yaw(-dxPixels * kRadiansPerPixel, up);
    Eigen::Vector3d o = yaw * offset;
    const Eigen::Vector3d right = (camera_.lookAt - camera_.eye).cross(up).normalized();
    const Eigen::Vector3d pitched = Eigen::AngleAxisd(-dyPixels * kRadiansPerPixel, yaw * right) * o;
    if (std::abs(pitched.normalized().dot(up)) < kPoleCosine) o = pitched;
    camera_.eye = camera_.lookAt + o;
}

void OrbitController::Pan(double dxPixels, double dyPixels, double pixelScale) {
    const double perPixel = camera_.PixelFootprintAt(camera_.LookAtDistance()) * pixelScale;
    const Eigen::Vector3d shift = perPixel * (-dxPixels * camera_.Right() + dyPixels * camera_.TrueUp());
    camera_.eye += shift, camera_.lookAt += shift;
}

void OrbitController::Zoom(double wheelSteps) {
    const double f = std::pow(kZoomPerStep, wheelSteps);
    if (camera_.orthographic) camera_.orthoHeight *= f;
    else camera_.eye = camera_.lookAt + f * (camera_.eye - camera_.lookAt);
}

void OrbitController::SteadyOrbitStep() {
    camera_.eye = camera_.lookAt + Eigen::AngleAxisd(kSteadyDegreesPerStep * std::numbers::pi / 180, camera_.up.normalized()) *
                                       (camera_.eye - camera_.lookAt);
}

}  // namespace lucent::camera
