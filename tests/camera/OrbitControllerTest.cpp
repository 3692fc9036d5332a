#include "lucent/camera/OrbitController.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace lucent::camera {
namespace {

// Looking along +y at the origin from 10 away, z up.
Camera Start() {
    Camera c;
    c.eye = {0, -10, 0}, c.lookAt = {0, 0, 0}, c.up = {0, 0, 1};
    c.fovYDegrees = 90, c.width = 100, c.height = 100;
    return c;
}

TEST(OrbitController, OrbitKeepsTheDistanceAndTheLookAt) {
    Camera c = Start();
    c.lookAt = {1, 2, 3}, c.eye = {1, -8, 3};
    OrbitController(c).Orbit(37, -21);
    EXPECT_NEAR(c.LookAtDistance(), 10.0, 1e-12);
    EXPECT_EQ(c.lookAt, Eigen::Vector3d(1, 2, 3));
    EXPECT_FALSE(c.eye.isApprox(Eigen::Vector3d(1, -8, 3)));
}

TEST(OrbitController, HorizontalDragYawsAboutUp) {
    Camera c = Start();
    // 0.008 rad a pixel: pi/2 is 196.35 pixels; dragging right turns the eye to -x.
    OrbitController(c).Orbit(std::numbers::pi / 2 / 0.008, 0);
    EXPECT_NEAR(c.eye.x(), -10.0, 1e-9);
    EXPECT_NEAR(c.eye.y(), 0.0, 1e-9);
    EXPECT_NEAR(c.eye.z(), 0.0, 1e-9);
}

TEST(OrbitController, AFullTurnOfYawReturnsTheEye) {
    Camera c = Start();
    c.eye = {3, -8, 4};
    OrbitController(c).Orbit(2 * std::numbers::pi / OrbitController::kRadiansPerPixel, 0);
    EXPECT_NEAR((c.eye - Eigen::Vector3d(3, -8, 4)).norm(), 0.0, 1e-9);
    // 720 steady steps of 0.5 degrees: a full turn too.
    Camera d = Start();
    d.eye = {3, -8, 4};
    for (int i = 0; i < 720; ++i) OrbitController(d).SteadyOrbitStep();
    EXPECT_NEAR((d.eye - Eigen::Vector3d(3, -8, 4)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(d.LookAtDistance(), std::sqrt(89.0), 1e-9);
}

TEST(OrbitController, PitchStopsShortOfThePole) {
    Camera c = Start();
    // 10 pixels = 0.08 rad of elevation a drag: 18 drags reach 1.44 rad (82.5 degrees);
    // the 19th would pass asin(0.995) = 84.3 degrees and is refused.
    for (int i = 0; i < 40; ++i) OrbitController(c).Orbit(0, 10);
    EXPECT_NEAR(c.eye.z() / c.LookAtDistance(), std::sin(1.44), 1e-9);
    EXPECT_NEAR(c.eye.x(), 0.0, 1e-9);
    EXPECT_NEAR(c.LookAtDistance(), 10.0, 1e-9);
    // And the same the other way, below.
    Camera d = Start();
    for (int i = 0; i < 40; ++i) OrbitController(d).Orbit(0, -10);
    EXPECT_NEAR(d.eye.z() / d.LookAtDistance(), -std::sin(1.44), 1e-9);
}

TEST(OrbitController, PanMovesEyeAndLookAtByTheSameVector) {
    Camera c = Start();
    // Footprint at distance 10 with a 90-degree field of view over 100 rows: 0.2 a pixel.
    OrbitController(c).Pan(10, 5, 1);
    EXPECT_TRUE(c.eye.isApprox(Eigen::Vector3d(-2, -10, 1), 1e-12));
    EXPECT_TRUE(c.lookAt.isApprox(Eigen::Vector3d(-2, 0, 1), 1e-12));
    // Two framebuffer pixels a window pixel: twice as far.
    Camera d = Start();
    OrbitController(d).Pan(10, 5, 2);
    EXPECT_TRUE((d.eye - Eigen::Vector3d(0, -10, 0)).isApprox(Eigen::Vector3d(-4, 0, 2), 1e-12));
    EXPECT_TRUE((d.eye - d.lookAt).isApprox(Eigen::Vector3d(0, -10, 0), 1e-12));
}

TEST(OrbitController, ZoomScalesTheDistanceOrTheOrthoHeight) {
    Camera c = Start();
    OrbitController(c).Zoom(1);
    EXPECT_NEAR(c.LookAtDistance(), 8.5, 1e-12);
    EXPECT_TRUE(c.Forward().isApprox(Eigen::Vector3d(0, 1, 0)));
    OrbitController(c).Zoom(-2);
    EXPECT_NEAR(c.LookAtDistance(), 10 / 0.85, 1e-12);

    Camera o = Start();
    o.orthographic = true, o.orthoHeight = 4;
    OrbitController(o).Zoom(2);
    EXPECT_NEAR(o.orthoHeight, 4 * 0.7225, 1e-12);
    EXPECT_EQ(o.eye, Eigen::Vector3d(0, -10, 0));  // the eye stays: it would change nothing
}

}  // namespace
}  // namespace lucent::camera
