// Named views: elevations look square onto the dominant wall, a plan looks straight down
// with that wall's normal up on screen, and without walls a plan is north up.
#include <gtest/gtest.h>

#include <cmath>

#include "lucent/figures/NamedViews.h"

namespace lucent::figures {
namespace {

analysis::SceneOrientations WallsAt(double degrees) {
    analysis::SceneOrientations o;
    analysis::DominantDirection floor, wall;
    floor.normal = {0, 0, 1}, floor.kind = analysis::SurfaceKind::Horizontal, floor.fraction = 0.5;
    const double a = degrees * M_PI / 180;
    wall.normal = {std::cos(a), std::sin(a), 0.01}, wall.kind = analysis::SurfaceKind::Vertical, wall.fraction = 0.3;
    o.directions = {floor, wall};
    return o;
}

TEST(NamedViews, ElevationsAreSquareToTheDominantWall) {
    const analysis::SceneOrientations o = WallsAt(30);
    const Eigen::Vector3d up(0, 0, 1), lo(-5, -5, 0), hi(5, 5, 3);
    const Eigen::Vector3d wall(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
    const Eigen::Vector3d facade = FacadeDirection(up, &o);
    EXPECT_NEAR(facade.dot(wall), 1.0, 1e-9);  // made horizontal
    const camera::Camera front = NamedViewCamera(NamedView::Front, lo, hi, up, &o, 45, true, 200, 100);
    EXPECT_NEAR(front.Forward().dot(wall), 1.0, 1e-12);
    EXPECT_NEAR(front.TrueUp().dot(up), 1.0, 1e-12);
    const camera::Camera back = NamedViewCamera(NamedView::Back, lo, hi, up, &o, 45, true, 200, 100);
    EXPECT_NEAR(back.Forward().dot(wall), -1.0, 1e-12);
    const camera::Camera right = NamedViewCamera(NamedView::Right, lo, hi, up, &o, 45, true, 200, 100);
    EXPECT_NEAR(right.Forward().dot(front.Right()), -1.0, 1e-12);  // the eye on the front view's right
    const camera::Camera top = NamedViewCamera(NamedView::Top, lo, hi, up, &o, 45, true, 200, 100);
    EXPECT_NEAR(top.Forward().z(), -1.0, 1e-12);
    EXPECT_NEAR(top.TrueUp().dot(wall), 1.0, 1e-12);
    // Every view frames the same box: its centre is looked at.
    EXPECT_NEAR((top.lookAt - Eigen::Vector3d(0, 0, 1.5)).norm(), 0, 1e-12);
}

TEST(NamedViews, APlanWithoutWallsIsNorthUp) {
    const camera::Camera top = NamedViewCamera(NamedView::Top, {0, 0, 0}, {10, 20, 1}, {0, 0, 1}, nullptr, 45, true, 64, 64);
    EXPECT_NEAR(top.TrueUp().y(), 1.0, 1e-12);
    EXPECT_NEAR(top.Right().x(), 1.0, 1e-12);
}

TEST(NamedViews, ParsesTheSixNames) {
    for (const char* n : {"top", "bottom", "front", "back", "left", "right"}) {
        auto v = ParseNamedView(n);
        ASSERT_TRUE(v);
        EXPECT_STREQ(Name(*v), n);
    }
    EXPECT_EQ(ParseNamedView("side").error(), "view_from: expected top, bottom, front, back, left or right, got 'side'");
}

}  // namespace
}  // namespace lucent::figures
