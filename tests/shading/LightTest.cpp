#include "lucent/shading/Light.h"

#include <gtest/gtest.h>

namespace lucent::shading {
namespace {

const Eigen::Vector3d kUpZ(0, 0, 1);

TEST(Light, ViewPresetsAndTheirSums) {
    EXPECT_TRUE(ParseLight("front", LightSpace::View, kUpZ)->direction.isApprox(Eigen::Vector3d(0, 0, 1)));
    EXPECT_TRUE(ParseLight("bottom", LightSpace::View, kUpZ)->direction.isApprox(Eigen::Vector3d(0, -1, 0)));
    EXPECT_TRUE(ParseLight("front-left", LightSpace::View, kUpZ)
                    ->direction.isApprox(Eigen::Vector3d(-1, 0, 1).normalized()));
    EXPECT_FALSE(ParseLight("front-back", LightSpace::View, kUpZ));
    EXPECT_FALSE(ParseLight("sideways", LightSpace::View, kUpZ));
}

TEST(Light, WorldPresetsFollowTheWorldUp) {
    EXPECT_TRUE(ParseLight("top", LightSpace::World, kUpZ)->direction.isApprox(kUpZ));
    EXPECT_TRUE(ParseLight("bottom", LightSpace::World, Eigen::Vector3d(0, 1, 0))
                    ->direction.isApprox(Eigen::Vector3d(0, -1, 0)));
    EXPECT_TRUE(ParseLight("-x", LightSpace::World, kUpZ)->direction.isApprox(Eigen::Vector3d(-1, 0, 0)));
    EXPECT_FALSE(ParseLight("front", LightSpace::World, kUpZ));
}

TEST(Light, ExplicitDirectionsAreNormalised) {
    EXPECT_TRUE(ParseLight("3,0,4", LightSpace::World, kUpZ)->direction.isApprox(Eigen::Vector3d(0.6, 0, 0.8)));
    EXPECT_EQ(ParseLight("0,0,0", LightSpace::View, kUpZ).error(), "light: direction '0,0,0' has no length");
    EXPECT_FALSE(ParseLight("1,x,0", LightSpace::View, kUpZ));
}

TEST(Light, ViewSpaceTurnsWithTheCamera) {
    camera::Camera c;
    c.eye = {0, -10, 0}, c.lookAt = {0, 0, 0}, c.up = {0, 0, 1};
    // "front" points from the scene toward the viewer: -y here.
    EXPECT_TRUE(WorldLightDirection(*ParseLight("front", LightSpace::View, kUpZ), c).isApprox(Eigen::Vector3d(0, -1, 0)));
    EXPECT_TRUE(WorldLightDirection(*ParseLight("right", LightSpace::View, kUpZ), c).isApprox(Eigen::Vector3d(1, 0, 0)));
    EXPECT_TRUE(WorldLightDirection(*ParseLight("top", LightSpace::View, kUpZ), c).isApprox(Eigen::Vector3d(0, 0, 1)));
    EXPECT_TRUE(WorldLightDirection(*ParseLight("+x", LightSpace::World, kUpZ), c).isApprox(Eigen::Vector3d(1, 0, 0)));
}

TEST(Light, ParsesSpaces) {
    EXPECT_EQ(*ParseLightSpace("world"), LightSpace::World);
    EXPECT_EQ(ParseLightSpace("screen").error(), "light_space: expected view or world, got 'screen'");
}

}  // namespace
}  // namespace lucent::shading
