#include "lucent/index/NeighbourGrid.h"

#include <algorithm>
#include <limits>

#include <gtest/gtest.h>

#include "TestScenes.h"
#include "lucent/core/Random.h"

namespace lucent::index {
namespace {

// A surface scene plus a sprinkling of points in the volume and a few far outliers.
PointCloud MixedCloud() {
    test::SceneBuilder scene(7);
    scene.Building(40);
    PointCloud cloud = scene.Cloud();
    Rng rng(8);
    const auto u = [&] { return rng.Uniform(-12.f, 12.f); };
    for (int i = 0; i < 500; ++i) cloud.x.push_back(u()), cloud.y.push_back(u()), cloud.z.push_back(u() * 0.5f);
    for (float far : {300.f, -250.f}) cloud.x.push_back(far), cloud.y.push_back(far), cloud.z.push_back(far);
    cloud.nx.clear(), cloud.ny.clear(), cloud.nz.clear();
    return cloud;
}

std::vector<Neighbour> BruteRadius(const PointCloud& cloud, const Eigen::Vector3f& p, float radius) {
    std::vector<Neighbour> out;
    for (std::size_t i = 0; i < cloud.Size(); ++i) {
        const float dx = cloud.x[i] - p.x(), dy = cloud.y[i] - p.y(), dz = cloud.z[i] - p.z();
        const float d2 = dx * dx + dy * dy + dz * dz;
        if (d2 <= radius * radius) out.push_back({std::uint32_t(i), d2});
    }
    return out;
}

bool Nearer(const Neighbour& a, const Neighbour& b) {
    return a.distanceSquared < b.distanceSquared || (a.distanceSquared == b.distanceSquared && a.index < b.index);
}

std::vector<Eigen::Vector3f> QueryPoints(const PointCloud& cloud) {
    std::vector<Eigen::Vector3f> queries;
    for (std::size_t i = 0; i < cloud.Size(); i += 97) queries.push_back(cloud.Local(i));
    Rng rng(9);
    const auto u = [&] { return rng.Uniform(-15.f, 15.f); };
    for (int i = 0; i < 50; ++i) queries.push_back({u(), u(), u()});
    queries.emplace_back(1000.f, 0.f, 0.f);  // outside every cell
    return queries;
}

TEST(NeighbourGrid, RadiusQueryMatchesBruteForce) {
    const PointCloud cloud = MixedCloud();
    for (double cellSize : {0.3, 0.7, 2.0}) {
        auto grid = NeighbourGrid::Build(cloud, cellSize, 2);
        ASSERT_TRUE(grid) << grid.error();
        EXPECT_EQ(grid->IndexedPoints(), cloud.Size());
        std::vector<Neighbour> found;
        for (const float radius : {0.f, 0.25f, 0.7f, 1.9f})
            for (const Eigen::Vector3f& p : QueryPoints(cloud)) {
                grid->RadiusQuery(p, radius, found);
                std::vector<Neighbour> expected = BruteRadius(cloud, p, radius);
                std::sort(found.begin(), found.end(), Nearer);
                std::sort(expected.begin(), expected.end(), Nearer);
                ASSERT_EQ(found.size(), expected.size()) << "cell " << cellSize << " radius " << radius;
                for (std::size_t j = 0; j < found.size(); ++j) {
                    EXPECT_EQ(found[j].index, expected[j].index);
                    EXPECT_EQ(found[j].distanceSquared, expected[j].distanceSquared);
                }
            }
    }
}

// CountWithin reads quantised positions (1/65536 of a cell): it must count every point
// clearly inside the radius and none clearly outside.
TEST(NeighbourGrid, CountWithinMatchesBruteForceUpToQuantisation) {
    const PointCloud cloud = MixedCloud();
    for (double cellSize : {0.3, 0.7, 2.0}) {
        auto grid = NeighbourGrid::Build(cloud, cellSize, 2);
        ASSERT_TRUE(grid) << grid.error();
        const float slack = float(cellSize) * 4e-5f;  // a few quantisation steps
        std::size_t nonTrivial = 0;
        for (std::size_t c = 0; c < grid->CellCount(); c += 7)
            for (const double radius : {cellSize, 0.4 * cellSize}) {
                const std::uint32_t s = grid->CellBegin(c);
                const Eigen::Vector3f p = cloud.Local(grid->OriginalIndex(s));
                const std::uint32_t n = grid->CountWithin(c, s, radius);
                EXPECT_GE(n, BruteRadius(cloud, p, float(radius) - slack).size()) << "cell size " << cellSize;
                EXPECT_LE(n, BruteRadius(cloud, p, float(radius) + slack).size()) << "cell size " << cellSize;
                EXPECT_GE(n, 1u);  // the point itself
                nonTrivial += n > 5;
            }
        EXPECT_GT(nonTrivial, 20u) << "cell size " << cellSize;
    }
}

TEST(NeighbourGrid, KnnQueryMatchesBruteForce) {
    const PointCloud cloud = MixedCloud();
    for (double cellSize : {0.2, 0.6, 3.0}) {
        auto grid = NeighbourGrid::Build(cloud, cellSize, 2);
        ASSERT_TRUE(grid) << grid.error();
        std::vector<Neighbour> found;
        for (const int k : {1, 16, 50})
            for (const Eigen::Vector3f& p : QueryPoints(cloud)) {
                grid->KnnQuery(p, k, found);
                std::vector<Neighbour> expected = BruteRadius(cloud, p, std::numeric_limits<float>::max());
                std::sort(expected.begin(), expected.end(), Nearer);
                expected.resize(std::size_t(k));
                ASSERT_EQ(found.size(), expected.size());
                for (std::size_t j = 0; j < found.size(); ++j) {
                    EXPECT_EQ(found[j].index, expected[j].index) << "cell " << cellSize << " k " << k << " rank " << j;
                    EXPECT_EQ(found[j].distanceSquared, expected[j].distanceSquared);
                }
            }
    }
}

TEST(NeighbourGrid, KnnQueryReturnsEveryPointWhenFewerThanK) {
    PointCloud cloud;
    cloud.x = {0, 1, 2}, cloud.y = {0, 0, 0}, cloud.z = {0, 0, 0};
    auto grid = NeighbourGrid::Build(cloud, 0.1);
    ASSERT_TRUE(grid);
    std::vector<Neighbour> found;
    grid->KnnQuery({2.2f, 0, 0}, 10, found);
    ASSERT_EQ(found.size(), 3u);
    EXPECT_EQ(found[0].index, 2u);
    EXPECT_EQ(found[2].index, 0u);
}

TEST(NeighbourGrid, SortsPointsIntoContiguousCells) {
    const PointCloud cloud = MixedCloud();
    auto grid = NeighbourGrid::Build(cloud, 0.5, 2);
    ASSERT_TRUE(grid);
    std::vector<bool> seen(cloud.Size(), false);
    for (std::size_t c = 0; c < grid->CellCount(); ++c) {
        const CellCoord coord = grid->Coord(c);
        EXPECT_EQ(grid->FindCell(coord), std::int64_t(c));
        for (std::uint32_t s = grid->CellBegin(c); s < grid->CellBegin(c + 1); ++s) {
            const std::uint32_t i = grid->OriginalIndex(s);
            EXPECT_FALSE(seen[i]);
            seen[i] = true;
            const CellCoord own = grid->CellOf(cloud.Local(i));
            const CellCoord last = grid->CellsPerAxis();  // the far corner rounds into the last cell
            EXPECT_EQ(std::min(own.x, last.x - 1), coord.x);
            EXPECT_EQ(std::min(own.y, last.y - 1), coord.y);
            EXPECT_EQ(std::min(own.z, last.z - 1), coord.z);
            // The quantised position reproduces the point to h / 65536.
            const Eigen::Vector3d local =
                (Eigen::Vector3d(coord.x, coord.y, coord.z) + grid->LocalPosition(s).cast<double>()) * grid->CellSize() +
                grid->Min();
            EXPECT_LT((local - cloud.Local(i).cast<double>()).cwiseAbs().maxCoeff(), 0.5 / 65536 + 1e-6);
        }
    }
    EXPECT_EQ(std::count(seen.begin(), seen.end(), true), std::ptrdiff_t(cloud.Size()));
}

TEST(NeighbourGrid, LeavesOutNonFinitePoints) {
    PointCloud cloud;
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    cloud.x = {0, nan, 1, 2}, cloud.y = {0, 0, inf, 0}, cloud.z = {0, 0, 0, 0};
    auto grid = NeighbourGrid::Build(cloud, 1.0);
    ASSERT_TRUE(grid) << grid.error();
    EXPECT_EQ(grid->IndexedPoints(), 2u);
    EXPECT_EQ(grid->SkippedPoints(), 2u);
    std::vector<Neighbour> found;
    grid->RadiusQuery({0, 0, 0}, 5.f, found);
    EXPECT_EQ(found.size(), 2u);
}

TEST(NeighbourGrid, BuildsAnEmptyGridFromAnEmptyCloud) {
    auto grid = NeighbourGrid::Build(PointCloud{}, 1.0);
    ASSERT_TRUE(grid);
    EXPECT_EQ(grid->CellCount(), 0u);
    std::vector<Neighbour> found;
    grid->KnnQuery({0, 0, 0}, 3, found);
    EXPECT_TRUE(found.empty());
    grid->RadiusQuery({0, 0, 0}, 3, found);
    EXPECT_TRUE(found.empty());
}

TEST(NeighbourGrid, RejectsACellSizeThatIsNotPositive) {
    PointCloud cloud;
    cloud.x = {0}, cloud.y = {0}, cloud.z = {0};
    for (double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
        auto grid = NeighbourGrid::Build(cloud, bad);
        ASSERT_FALSE(grid);
        EXPECT_NE(grid.error().find("cell size must be positive"), std::string::npos) << grid.error();
    }
}

TEST(NeighbourGrid, RejectsMoreCellsThanMortonCodesHold) {
    PointCloud cloud;
    cloud.x = {0, 1e6f}, cloud.y = {0, 0}, cloud.z = {0, 0};
    auto grid = NeighbourGrid::Build(cloud, 0.01);
    ASSERT_FALSE(grid);
    EXPECT_NE(grid.error().find("too small for an extent"), std::string::npos) << grid.error();
}

TEST(NeighbourGrid, FailsWithCancelledWhenTheTokenIsCancelled) {
    PointCloud cloud;
    cloud.x = {0, 1}, cloud.y = {0, 0}, cloud.z = {0, 0};
    CancelToken token;
    token.Cancel();
    auto grid = NeighbourGrid::Build(cloud, 0.5, 0, {}, &token);
    ASSERT_FALSE(grid);
    EXPECT_EQ(grid.error(), "cancelled");
    token.Reset();
    EXPECT_TRUE(NeighbourGrid::Build(cloud, 0.5, 0, {}, &token));
}

}  // namespace
}  // namespace lucent::index
