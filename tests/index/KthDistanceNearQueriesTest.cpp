#include "lucent/index/KthDistanceNearQueries.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "TestScenes.h"
#include "lucent/index/NeighbourGrid.h"

namespace lucent::index {
namespace {

// The statistic from a grid of every point: the reference the near-queries answer must equal.
double MedianOnFullGrid(const PointCloud& cloud, const std::vector<std::uint32_t>& queries, int k) {
    auto grid = NeighbourGrid::Build(cloud, 0.05);
    EXPECT_TRUE(grid);
    std::vector<float> d;
    std::vector<Neighbour> found;
    for (const std::uint32_t q : queries) {
        grid->KnnQuery(cloud.Local(q), k + 1, found);
        d.push_back(std::sqrt(found.back().distanceSquared));
    }
    std::nth_element(d.begin(), d.begin() + std::ptrdiff_t((d.size() - 1) / 2), d.end());
    return d[(d.size() - 1) / 2];
}

// A building (walls, floors) and a dense patch on one wall: densities differ 16-fold.
PointCloud UnevenScene() {
    test::SceneBuilder scene(31, 0.005f);
    scene.Building(60);
    scene.Parallelogram({1, 0, 0.5f}, {1, 0, 0}, {0, 0, 1}, 16 * 60);
    return scene.Cloud();
}

TEST(KthDistanceNearQueries, EqualsTheFullGridAnswerForAnyFairCellSize) {
    const PointCloud cloud = UnevenScene();
    std::vector<std::uint32_t> queries;
    for (std::size_t i = 0; i < cloud.Size(); i += 37) queries.push_back(std::uint32_t(i));
    const double expected = MedianOnFullGrid(cloud, queries, 20);
    ASSERT_GT(expected, 0);
    for (const double scale : {1.5, 2.0, 3.0}) {
        const auto near = MedianKthDistanceNearQueries(cloud, queries, 20, scale * expected, 2);
        ASSERT_TRUE(near) << "cell " << scale << " x the distance";
        EXPECT_EQ(*near, expected) << "cell " << scale << " x the distance";
    }
}

TEST(KthDistanceNearQueries, DeclinesWhereTheCellsAreFarTooSmall) {
    const PointCloud cloud = UnevenScene();
    std::vector<std::uint32_t> queries;
    for (std::size_t i = 0; i < cloud.Size(); i += 37) queries.push_back(std::uint32_t(i));
    const double expected = MedianOnFullGrid(cloud, queries, 20);
    EXPECT_FALSE(MedianKthDistanceNearQueries(cloud, queries, 20, 0.1 * expected, 2));
}

TEST(KthDistanceNearQueries, SkipsNonFinitePoints) {
    PointCloud cloud = UnevenScene();
    std::vector<std::uint32_t> queries;
    for (std::size_t i = 0; i < cloud.Size(); i += 37) queries.push_back(std::uint32_t(i));
    const double expected = MedianOnFullGrid(cloud, queries, 20);
    // Non-finite points are neither indexed by the grid nor kept here.
    for (std::size_t i = 5; i < cloud.Size(); i += 37) cloud.x[i] = std::numeric_limits<float>::quiet_NaN();
    const auto near = MedianKthDistanceNearQueries(cloud, queries, 20, 2 * expected, 1);
    ASSERT_TRUE(near);
    EXPECT_EQ(*near, MedianOnFullGrid(cloud, queries, 20));
    EXPECT_GT(*near, 0);
    (void)expected;
}

}  // namespace
}  // namespace lucent::index
