// Reads the real scans in ../shared/data (skipped where a clone does not have them) and
// checks them against the figures in their SOURCE.txt.
#include <filesystem>

#include <gtest/gtest.h>

#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {
namespace {

const std::filesystem::path kData = LUCENT_SHARED_DATA_DIR;

TEST(RealData, LionPlyMatchesItsSourceFigures) {
    const auto path = kData / "potree_lion_takanawa" / "lion_takanawa_normals.ply";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (real scans live outside the repo)";
    auto cloud = ReadPointCloud(path);
    ASSERT_TRUE(cloud) << cloud.error();
    // SOURCE.txt: 341989 vertices, x y z red green blue nx ny nz, bounding box
    // min=(-4.985, 1.039, -3.445) max=(-0.789, 6.7235, 1.1235).
    EXPECT_EQ(cloud->Size(), 341989u);
    EXPECT_TRUE(cloud->HasColour());
    EXPECT_TRUE(cloud->HasNormals());
    EXPECT_TRUE(cloud->attributes.empty());
    EXPECT_TRUE(cloud->origin.isZero());
    const Bounds b = ComputeBounds(*cloud);
    EXPECT_NEAR(b.min.x(), -4.985, 1e-4);
    EXPECT_NEAR(b.min.y(), 1.039, 1e-4);
    EXPECT_NEAR(b.min.z(), -3.445, 1e-4);
    EXPECT_NEAR(b.max.x(), -0.789, 1e-4);
    EXPECT_NEAR(b.max.y(), 6.7235, 1e-4);
    EXPECT_NEAR(b.max.z(), 1.1235, 1e-4);
    // Decoded octahedral normals are unit length.
    std::size_t unit = 0;
    for (std::size_t i = 0; i < cloud->Size(); ++i) {
        const float n2 = cloud->nx[i] * cloud->nx[i] + cloud->ny[i] * cloud->ny[i] + cloud->nz[i] * cloud->nz[i];
        unit += std::abs(n2 - 1.f) < 1e-3f;
    }
    EXPECT_GT(unit, cloud->Size() * 99 / 100);
}

}  // namespace
}  // namespace lucent::io
