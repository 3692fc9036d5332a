#include "lucent/spbr/Picking.h"

#include <gtest/gtest.h>

#include "../render_cpu/TestScenes.h"

namespace lucent::spbr {
namespace {

using render_cpu::testing::AddHorizontalRect;

// Two horizontal planes seen from above, the near one sparse (see-through), the far one
// dense, plus a wall: picking the centre finds both planes as layers, and the dense far
// one contributes most.
struct Scene {
    spbr::SplatBuffer buffer;
    spbr::FrameSettings frame;
};

Scene TwoFloors() {
    PointCloud cloud;
    AddHorizontalRect(cloud, 150000, -5, 5, -5, 5, 2, PackRgb(255, 0, 0), 1, /*randomNormalSign=*/true);
    AddHorizontalRect(cloud, 600000, -5, 5, -5, 5, 0, PackRgb(0, 255, 0), 2, /*randomNormalSign=*/true);
    Scene s;
    s.buffer = spbr::BuildSplatBuffer(cloud, {}, 40, 3);
    s.frame.camera.eye = {0.3, -0.2, 10}, s.frame.camera.lookAt = {0, 0, 0}, s.frame.camera.up = {0, 1, 0};
    s.frame.camera.width = s.frame.camera.height = 128;
    s.frame.crossSection = spbr::DefaultCrossSection(s.frame.camera, 1.0);
    return s;
}

TEST(Picking, FindsBothFloorsAndTheDenserOneContributesMost) {
    const Scene s = TwoFloors();
    const PickResult pick = PickLayers(s.buffer, s.frame, 64, 64);
    ASSERT_EQ(pick.layers.size(), 2u);
    EXPECT_LT(pick.layers[0].depth, pick.layers[1].depth);
    EXPECT_NEAR(pick.layers[0].position.z(), 2.0, 1e-3);
    EXPECT_NEAR(pick.layers[1].position.z(), 0.0, 1e-3);
    EXPECT_EQ(pick.mostContributing, 1);
    EXPECT_GT(pick.layers[1].subsetsWon, pick.layers[0].subsetsWon);
    EXPECT_LE(pick.layers[0].subsetsWon + pick.layers[1].subsetsWon, 40);
}

TEST(Picking, NormalsAreAveragedAndTurnedTowardTheEye) {
    const Scene s = TwoFloors();  // half the normals point down
    const PickResult pick = PickLayers(s.buffer, s.frame, 64, 64);
    ASSERT_FALSE(pick.layers.empty());
    for (const auto& layer : pick.layers) EXPECT_GT(layer.normal.z(), 0.999);
}

TEST(Picking, NothingUnderAnEmptyPixel) {
    Scene s = TwoFloors();
    s.frame.camera.lookAt = {40, 0, 0}, s.frame.camera.eye = {40, 0, 10};
    const PickResult pick = PickLayers(s.buffer, s.frame, 64, 64);
    EXPECT_TRUE(pick.layers.empty());
    EXPECT_EQ(pick.mostContributing, -1);
}

// A sparse cloud: the pixel itself is rarely covered, a few pixels of slack find it.
TEST(Picking, SlackFindsASparseSurfaceNearTheCursor) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 300, -5, 5, -5, 5, 0, PackRgb(0, 0, 255), 4);
    const spbr::SplatBuffer buffer = spbr::BuildSplatBuffer(cloud, {}, 4, 3);
    spbr::FrameSettings frame;
    frame.camera = render_cpu::testing::TopDownOrtho(10, 100);
    frame.crossSection = spbr::DefaultCrossSection(frame.camera, 1.0);
    int exact = 0, withSlack = 0;
    for (int y = 10; y < 90; y += 8)
        for (int x = 10; x < 90; x += 8) {
            exact += !PickLayers(buffer, frame, x, y).layers.empty();
            withSlack += !PickLayers(buffer, frame, x, y, 0, 6).layers.empty();
        }
    EXPECT_LT(exact, 20);         // 300 points of 10000 pixels: about 3% covered
    EXPECT_GT(withSlack, 2 * exact + 20);  // a 13 x 13 window holds one point on average
}

}  // namespace
}  // namespace lucent::spbr
