#include "lucent/camera/Camera.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace lucent::camera {
namespace {

TEST(Camera, BasisIsRightHandedWithUpAlongTheHint) {
    Camera c;
    c.eye = {0, -10, 0}, c.lookAt = {0, 0, 0}, c.up = {0, 0, 1};
    EXPECT_TRUE(c.Forward().isApprox(Eigen::Vector3d(0, 1, 0)));
    EXPECT_TRUE(c.Right().isApprox(Eigen::Vector3d(1, 0, 0)));
    EXPECT_TRUE(c.TrueUp().isApprox(Eigen::Vector3d(0, 0, 1)));
    // View space: z toward the viewer.
    EXPECT_TRUE((c.ViewFromWorld() * Eigen::Vector3d(0, -1, 0)).isApprox(Eigen::Vector3d(0, 0, 1)));
}

TEST(Camera, LookingAlongUpStillHasABasis) {
    Camera c;
    c.eye = {0, 0, 10}, c.lookAt = {0, 0, 0}, c.up = {0, 0, 1};
    EXPECT_NEAR(c.Right().norm(), 1.0, 1e-12);
    EXPECT_NEAR(c.Right().dot(c.Forward()), 0.0, 1e-12);
}

TEST(Camera, PixelFootprintFollowsDepthInPerspective) {
    Camera c;
    c.fovYDegrees = 90, c.height = 100;
    // tan(45 deg) = 1: the visible height at depth 5 is 10, so 0.1 per pixel.
    EXPECT_NEAR(c.PixelFootprintAt(5.0), 0.1, 1e-12);
    c.orthographic = true, c.orthoHeight = 20;
    EXPECT_NEAR(c.PixelFootprintAt(5.0), 0.2, 1e-12);
    EXPECT_NEAR(c.PixelFootprintAt(50.0), 0.2, 1e-12);
}

TEST(Camera, ProjectionPutsTheLookAtPointAtTheImageCentre) {
    Camera c;
    c.eye = {1000003, 2000004, 105}, c.lookAt = {1000000, 2000000, 100}, c.up = {0, 0, 1};
    c.width = 640, c.height = 480;
    const Eigen::Vector3d origin(1000000, 2000000, 100);
    const PixelProjection p = MakePixelProjection(c, origin);
    const Eigen::Vector3f d = Eigen::Vector3f(0, 0, 0) - p.eye;
    const float depth = d.dot(p.forward);
    EXPECT_NEAR(depth, float(c.LookAtDistance()), 1e-4);
    EXPECT_NEAR(p.cx + p.focalPx * d.dot(p.right) / depth, 320.f, 1e-3);
    EXPECT_NEAR(p.cy - p.focalPx * d.dot(p.up) / depth, 240.f, 1e-3);
}

TEST(Camera, FrameBoundsSeesTheWholeBoxFromAboveACorner) {
    const Eigen::Vector3d lo(-10, -6, 0), hi(10, 6, 8);
    const Camera c = FrameBounds(lo, hi, {0, 0, 1}, 45, false, 800, 600);
    EXPECT_GT(c.eye.z(), hi.z());                       // above
    EXPECT_LT(c.eye.y(), lo.y());                       // in front (south)
    EXPECT_GT(c.eye.x(), 0.0);                          // off to one side: oblique
    EXPECT_TRUE(c.lookAt.isApprox(0.5 * (lo + hi)));
    // Every corner projects inside the image.
    const PixelProjection p = MakePixelProjection(c, Eigen::Vector3d::Zero());
    for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3f corner(float(i & 1 ? hi.x() : lo.x()), float(i & 2 ? hi.y() : lo.y()),
                                     float(i & 4 ? hi.z() : lo.z()));
        const Eigen::Vector3f d = corner - p.eye;
        const float depth = d.dot(p.forward);
        ASSERT_GT(depth, 0.f);
        const float sx = p.cx + p.focalPx * d.dot(p.right) / depth;
        const float sy = p.cy - p.focalPx * d.dot(p.up) / depth;
        EXPECT_GT(sx, 0.f);
        EXPECT_LT(sx, 800.f);
        EXPECT_GT(sy, 0.f);
        EXPECT_LT(sy, 600.f);
    }
}

TEST(Camera, FrameBoundsHonoursAnotherUp) {
    const Camera c = FrameBounds({-1, -1, -1}, {1, 1, 1}, {0, 1, 0}, 45, false, 100, 100);
    EXPECT_GT(c.eye.y(), 1.0);
    EXPECT_TRUE(c.up.isApprox(Eigen::Vector3d(0, 1, 0)));
}

}  // namespace
}  // namespace lucent::camera
