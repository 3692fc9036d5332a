#include "lucent/io/ReadPointCloud.h"

#include <gtest/gtest.h>

#include "TestFiles.h"

namespace lucent::io {
namespace {

PointCloud Points(Eigen::Vector3d origin, std::vector<float> x) {
    PointCloud c;
    c.origin = origin;
    c.x = x, c.y = std::vector<float>(x.size(), 1.f), c.z = std::vector<float>(x.size(), 2.f);
    return c;
}

TEST(ReadPointCloud, PicksTheReaderByExtensionIgnoringCase) {
    const auto dir = test::TestDir();
    ASSERT_TRUE(WritePointCloud(Points({0, 0, 0}, {1, 2, 3}), dir / "UPPER.PLY"));
    auto cloud = ReadPointCloud(dir / "UPPER.PLY");
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->x, (std::vector<float>{1, 2, 3}));
}

TEST(ReadPointCloud, UnknownExtensionListsTheKnownOnes) {
    auto r = ReadPointCloud("scan.obj");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), "scan.obj: no point cloud reader for '.obj' (known: .ply, .las, .laz, .pcd, .pts, .ptx, .xyz, .txt, .csv, .spbr, .e57)");
    r = ReadPointCloud("scan");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), "scan: no file extension to pick a reader by (known: .ply, .las, .laz, .pcd, .pts, .ptx, .xyz, .txt, .csv, .spbr, .e57)");
    auto w = WritePointCloud(PointCloud{}, "out.obj");
    ASSERT_FALSE(w);
    EXPECT_EQ(w.error(), "out.obj: no point cloud writer for '.obj' (known: .ply, .las, .laz, .spbr)");
}

TEST(ReadPointCloud, ListsExtensionsForHelpTexts) {
    EXPECT_EQ(ReadableExtensions(), (std::vector<std::string_view>{".ply", ".las", ".laz", ".pcd", ".pts", ".ptx",
                                                                  ".xyz", ".txt", ".csv", ".spbr", ".e57"}));
    EXPECT_EQ(WritableExtensions(), (std::vector<std::string_view>{".ply", ".las", ".laz", ".spbr"}));
}

TEST(ReadPointCloud, SeveralFilesMergeIntoOneSceneAtTheFirstOrigin) {
    const auto dir = test::TestDir();
    PointCloud a = Points({500000, 4000000, 10}, {0, 1});
    PointCloud b = Points({500100, 4000000, 10}, {0.5f});
    b.rgba = {PackRgb(9, 8, 7)};
    ASSERT_TRUE(WritePointCloud(a, dir / "a.ply"));
    ASSERT_TRUE(WritePointCloud(b, dir / "b.ply"));
    const std::filesystem::path paths[] = {dir / "a.ply", dir / "b.ply"};
    auto merged = ReadPointClouds(paths);
    ASSERT_TRUE(merged) << merged.error();
    ASSERT_EQ(merged->Size(), 3u);
    EXPECT_EQ(merged->origin, Eigen::Vector3d(500000, 4000001, 12));  // a.ply's first point
    EXPECT_DOUBLE_EQ(merged->World(2).x(), 500100.5);
    ASSERT_TRUE(merged->HasColour());
    EXPECT_EQ(merged->rgba[2], PackRgb(9, 8, 7));
    EXPECT_EQ(merged->rgba[0], PackRgb(128, 128, 128));
}

TEST(ReadPointCloud, MergeStopsAtTheFirstBadFile) {
    const auto dir = test::TestDir();
    ASSERT_TRUE(WritePointCloud(Points({0, 0, 0}, {1}), dir / "a.ply"));
    test::WriteBytes(dir / "b.ply", "not ply");
    const std::filesystem::path paths[] = {dir / "a.ply", dir / "b.ply"};
    auto merged = ReadPointClouds(paths);
    ASSERT_FALSE(merged);
    EXPECT_EQ(merged.error(), (dir / "b.ply").string() + ": not a ply file (missing \"ply\" magic)");
    EXPECT_FALSE(ReadPointClouds({}));
}

}  // namespace
}  // namespace lucent::io
