#include "lucent/camera/Camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace lucent::camera {
namespace {

double Radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// Any unit vector orthogonal to v (v unit).
Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& v) {
    const Eigen::Vector3d a = std::abs(v.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    return (a - a.dot(v) * v).normalized();
}

}  // namespace

Eigen::Vector3d Camera::Forward() const {
    const Eigen::Vector3d f = lookAt - eye;
    return f.norm() > 0 ? Eigen::Vector3d(f.normalized()) : Eigen::Vector3d(0, 0, -1);
}

Eigen::Vector3d Camera::Right() const {
    const Eigen::Vector3d f = Forward();
    Eigen::Vector3d r = f.cross(up.normalized());
    // Looking straight along the up hint: any horizontal right will do.
    if (r.norm() < 1e-9) r = f.cross(AnyOrthogonal(f));
    return r.normalized();
}

Eigen::Vector3d Camera::TrueUp() const { return Right().cross(Forward()); }

double Camera::PixelFootprintAt(double depth) const {
    if (orthographic) return orthoHeight / height;
    return 2.0 * depth * std::tan(0.5 * Radians(fovYDegrees)) / height;
}

Eigen::Matrix3d Camera::ViewFromWorld() const {
    Eigen::Matrix3d m;
    m.row(0) = Right().transpose();
    m.row(1) = TrueUp().transpose();
    m.row(2) = -Forward().transpose();
    return m;
}

PixelProjection MakePixelProjection(const Camera& camera, const Eigen::Vector3d& origin) {
    PixelProjection p;
    p.eye = (camera.eye - origin).cast<float>();
    p.right = camera.Right().cast<float>();
    p.up = camera.TrueUp().cast<float>();
    p.forward = camera.Forward().cast<float>();
    p.cx = 0.5f * float(camera.width);
    p.cy = 0.5f * float(camera.height);
    p.orthographic = camera.orthographic;
    p.focalPx = float(0.5 * camera.height / std::tan(0.5 * Radians(camera.fovYDegrees)));
    p.pxPerWorld = float(camera.height / camera.orthoHeight);
    return p;
}

void HorizontalAxes(const Eigen::Vector3d& up, Eigen::Vector3d& h1, Eigen::Vector3d& h2) {
    const Eigen::Vector3d u = up.normalized();
    h1 = AnyOrthogonal(u);
    h2 = u.cross(h1);
}

Camera FrameBounds(const Eigen::Vector3d& boundsMin, const Eigen::Vector3d& boundsMax,
                   const Eigen::Vector3d& up, double fovYDegrees, bool orthographic,
                   int width, int height) {
    // Above the (+h1, -h2) corner: for up = +Z that is the south-east corner seen from
    // the south, i.e. a viewer standing at -Y, a little to +X, looking down at ~35 deg.
    Eigen::Vector3d h1, h2;
    const Eigen::Vector3d u = up.normalized();
    HorizontalAxes(u, h1, h2);
    const Eigen::Vector3d toEye = (0.55 * h1 - 1.0 * h2 + 0.8 * u).normalized();
    return FrameBoundsFrom(boundsMin, boundsMax, toEye, up, fovYDegrees, orthographic, width, height);
}

Camera FrameBoundsFrom(const Eigen::Vector3d& boundsMin, const Eigen::Vector3d& boundsMax,
                       const Eigen::Vector3d& toEye, const Eigen::Vector3d& up, double fovYDegrees,
                       bool orthographic, int width, int height) {
    Camera c;
    c.up = up.normalized();
    c.fovYDegrees = fovYDegrees;
    c.orthographic = orthographic;
    c.width = width;
    c.height = height;
    c.lookAt = 0.5 * (boundsMin + boundsMax);
    const double radius = std::max(0.5 * (boundsMax - boundsMin).norm(), 1e-6);

    // Fit the box's eight corners in both fields of view, with a 5% margin: a corner at
    // lateral offsets (x, y) and depth offset z from the look-at point needs an eye
    // distance D with |x| <= (D + z) tan(halfX) and |y| <= (D + z) tan(halfY).
    c.eye = c.lookAt + toEye;  // unit distance: only the basis matters here
    const Eigen::Vector3d right = c.Right(), trueUp = c.TrueUp(), forward = c.Forward();
    const double aspect = double(width) / double(height);
    const double tanY = std::tan(0.5 * Radians(fovYDegrees)), tanX = tanY * aspect;
    double distance = 0, halfHeight = 0;
    for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner(i & 1 ? boundsMax.x() : boundsMin.x(), i & 2 ? boundsMax.y() : boundsMin.y(),
                                     i & 4 ? boundsMax.z() : boundsMin.z());
        const Eigen::Vector3d d = corner - c.lookAt;
        const double x = std::abs(d.dot(right)), y = std::abs(d.dot(trueUp)), z = d.dot(forward);
        distance = std::max({distance, x / tanX - z, y / tanY - z});
        halfHeight = std::max({halfHeight, y, x / aspect});
    }
    // Keep the eye outside the box's bounding sphere, so near points are not huge.
    distance = std::max(1.05 * distance, 1.1 * radius);
    c.eye = c.lookAt + distance * toEye;
    c.orthoHeight = 2.1 * std::max(halfHeight, 1e-6);
    return c;
}

}  // namespace lucent::camera
