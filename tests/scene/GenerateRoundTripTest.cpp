#include <filesystem>

#include <gtest/gtest.h>

#include "lucent/io/ReadPointCloud.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::scene {
namespace {

TEST(GenerateScene, SurvivesAPlyRoundTripWithNormalsAndPartLabels) {
    SceneOptions options;
    options.kind = SceneKind::Building;
    options.points = 5000;
    options.normals = true;
    auto cloud = GenerateScene(options);
    ASSERT_TRUE(cloud) << cloud.error();
    const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "lucent_scene_building.ply";
    ASSERT_TRUE(io::WritePointCloud(*cloud, path));
    auto back = io::ReadPointCloud(path);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->x, cloud->x);
    EXPECT_EQ(back->z, cloud->z);
    EXPECT_EQ(back->rgba, cloud->rgba);
    EXPECT_EQ(back->nz, cloud->nz);
    const Attribute* part = back->FindAttribute(kPartAttribute);
    ASSERT_NE(part, nullptr);
    ASSERT_EQ(part->Type(), ScalarType::UInt8);
    EXPECT_EQ(part->As<std::uint8_t>(), cloud->FindAttribute(kPartAttribute)->As<std::uint8_t>());
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace lucent::scene
