// The slab loader the out-of-core density and normals share: the float interval
// SlabGrid::CoordinatesOf gives for a run of cells holds exactly the coordinates CellOf
// puts in those cells, and LoadSlab gives the same points and global ids, in id order,
// from the kept positions file and from the input itself.
#include "lucent/pipelines/OutOfCorePasses.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "lucent/io/PlyWriter.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::pipelines {
namespace {

TEST(SlabGrid, CoordinatesOfHoldExactlyTheCellsCellOfGives) {
    std::mt19937 random(5);
    for (const double cellSize : {0.0196461, 0.1, 0.35, 1.0 / 3.0}) {
        Bounds b;
        b.min = Eigen::Vector3f(-0.299f, -3.f, 1.5f), b.max = Eigen::Vector3f(20.3f, 4.f, 2.f);
        const SlabGrid grid(b, 0, cellSize);
        // Values around every cell edge (the float nearest it and its neighbours), beyond
        // the bounds (clamped into the end cells) and at random.
        std::vector<float> values;
        for (std::int64_t k = 0; k <= grid.Cells(); ++k) {
            float v = float(grid.Edge(k));
            for (int step = 0; step < 3; ++step) v = std::nextafter(v, -1e30f);
            for (int step = 0; step < 7; ++step, v = std::nextafter(v, 1e30f)) values.push_back(v);
        }
        std::uniform_real_distribution<float> anywhere(b.min.x() - 2, b.max.x() + 2);
        for (int i = 0; i < 20000; ++i) values.push_back(anywhere(random));
        values.insert(values.end(), {-1e30f, 1e30f, std::numeric_limits<float>::lowest(), std::numeric_limits<float>::max()});
        const std::int64_t n = grid.Cells();
        const std::pair<std::int64_t, std::int64_t> runs[] = {{0, 1}, {-3, 2}, {1, 2}, {n / 3, n / 2}, {n - 1, n + 4}, {-5, n + 5},
                                                              {n / 2, n}, {n, n + 1}, {-2, 0}};
        for (const auto& [c0, c1] : runs) {
            const auto [low, high] = grid.CoordinatesOf(c0, c1);
            std::size_t inside = 0;
            for (const float v : values) {
                const std::int64_t k = grid.CellOf(v);
                const bool expected = k >= c0 && k < c1;
                inside += expected;
                ASSERT_EQ(v >= low && v < high, expected)
                    << "cell size " << cellSize << ", cells [" << c0 << ", " << c1 << "), v " << v << " in cell " << k;
            }
            if (c0 < n && c1 > 0 && c1 > c0) {
                EXPECT_GT(inside, 0u) << c0 << " " << c1;
            }
        }
    }
}

TEST(LoadSlab, FromTheKeptPositionsOrTheInputTheSamePointsInIdOrder) {
    scene::SceneOptions o;
    o.points = 300000;
    auto cloud = scene::GenerateScene(o);
    ASSERT_TRUE(cloud.has_value());
    const auto path = std::filesystem::path(::testing::TempDir()) / "load_slab.ply";
    ASSERT_TRUE(io::WritePly(*cloud, path).has_value());
    const Bounds bounds = ComputeBounds(*cloud);
    const int axis = LongestAxis(bounds);
    const SlabGrid grid(bounds, axis, 0.05);
    const std::vector<float>& along = axis == 0 ? cloud->x : axis == 1 ? cloud->y : cloud->z;

    JobControl job;
    InputPasses kept(path, job), parsed(path, job);
    ASSERT_TRUE(kept.KeepPositions(::testing::TempDir()).has_value());
    ASSERT_TRUE(kept.Run("keeping", [](const PointCloud&, std::uint64_t) -> Result<void> { return {}; }).has_value());
    ASSERT_TRUE(kept.PositionsKept());
    const std::int64_t n = grid.Cells();
    for (const auto& [h0, h1] : {std::pair<std::int64_t, std::int64_t>{-2, n / 4}, {n / 4, n / 2 + 1}, {n - 7, n + 2}}) {
        std::vector<std::uint64_t> expected;
        for (std::size_t i = 0; i < cloud->Size(); ++i)
            if (const std::int64_t k = grid.CellOf(along[i]); k >= h0 && k < h1) expected.push_back(i);
        ASSERT_FALSE(expected.empty());
        for (InputPasses* in : {&kept, &parsed}) {
            const bool fromFile = in == &kept;
            auto slab = LoadSlab(*in, grid, h0, h1, "slab", in == &kept ? expected.size() : 0);
            ASSERT_TRUE(slab.has_value()) << slab.error();
            ASSERT_EQ(slab->ids, expected) << (fromFile ? "positions file" : "input");
            ASSERT_EQ(slab->points.Size(), expected.size());
            EXPECT_EQ(slab->points.origin, cloud->origin);
            for (std::size_t j = 0; j < expected.size(); ++j) {
                const std::size_t i = std::size_t(expected[j]);
                ASSERT_EQ(slab->points.x[j], cloud->x[i]);
                ASSERT_EQ(slab->points.y[j], cloud->y[i]);
                ASSERT_EQ(slab->points.z[j], cloud->z[i]);
            }
        }
    }
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace lucent::pipelines
