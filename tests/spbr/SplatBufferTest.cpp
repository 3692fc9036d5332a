#include "lucent/spbr/SplatBuffer.h"

#include <set>

#include <gtest/gtest.h>

#include "../common/CancelTesting.h"
#include "../render_cpu/TestScenes.h"

namespace lucent::spbr {
namespace {

PointCloud Cloud(std::size_t n) {
    PointCloud c;
    render_cpu::testing::AddHorizontalRect(c, n, 0, 1, 0, 1, 0, PackRgb(1, 2, 3), 5);
    return c;
}

TEST(SplatBuffer, EveryPointIsDrawnInExactlyItsMultiplicityOfDistinctSubsets) {
    const PointCloud cloud = Cloud(5000);
    const int repeat = 7;
    std::vector<std::uint16_t> m(cloud.Size());
    for (std::size_t i = 0; i < m.size(); ++i) m[i] = std::uint16_t(i % 9);  // 0..8, 8 > L_R is capped
    const SplatBuffer buffer = BuildSplatBuffer(cloud, m, repeat, 1);
    std::vector<std::set<int>> subsetsOf(buffer.splats.size());
    std::size_t draws = 0;
    for (int j = 0; j < repeat; ++j)
        buffer.ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) {
            for (std::size_t k = b; k < e; ++k) subsetsOf[k].insert(j), ++draws;
        });
    EXPECT_EQ(draws, buffer.DrawCount());
    // Which stored splat is which point: match by position (unique with this seed).
    std::size_t expectedStored = 0, expectedDraws = 0;
    for (auto v : m) expectedStored += v > 0, expectedDraws += std::min<int>(v, repeat);
    EXPECT_EQ(buffer.splats.size(), expectedStored);
    EXPECT_EQ(draws, expectedDraws);
    for (const auto& g : buffer.groups) {
        for (std::size_t k = g.bucketStart.front(); k < g.bucketStart.back(); ++k)
            EXPECT_EQ(int(subsetsOf[k].size()), g.multiplicity);
    }
}

TEST(SplatBuffer, SubsetsAreEquallySized) {
    const PointCloud cloud = Cloud(100000);
    const SplatBuffer buffer = BuildSplatBuffer(cloud, {}, 10, 2);
    ASSERT_EQ(buffer.groups.size(), 1u);
    const auto& start = buffer.groups[0].bucketStart;
    for (int j = 0; j < 10; ++j) EXPECT_NEAR(double(start[j + 1] - start[j]), 10000.0, 400.0);  // 4 sigma
}

TEST(SplatBuffer, SubsetOfAPointDependsOnlyOnTheSeed) {
    const PointCloud cloud = Cloud(2000);
    const SplatBuffer a = BuildSplatBuffer(cloud, {}, 10, 2);
    const SplatBuffer b = BuildSplatBuffer(cloud, {}, 10, 2);
    const SplatBuffer c = BuildSplatBuffer(cloud, {}, 10, 3);
    EXPECT_EQ(a.groups[0].bucketStart, b.groups[0].bucketStart);
    EXPECT_NE(a.groups[0].bucketStart, c.groups[0].bucketStart);
    EXPECT_EQ(0, std::memcmp(a.splats.data(), b.splats.data(), a.MemoryBytes()));
}

TEST(SplatBuffer, NeighboursInABucketAreNeighboursInSpace) {
    const PointCloud cloud = Cloud(50000);
    const SplatBuffer buffer = BuildSplatBuffer(cloud, {}, 1, 2);
    // Morton order: consecutive points are close; random order would average ~0.52.
    double step = 0;
    for (std::size_t k = 1; k < buffer.splats.size(); ++k)
        step += std::hypot(buffer.splats[k].x - buffer.splats[k - 1].x, buffer.splats[k].y - buffer.splats[k - 1].y);
    EXPECT_LT(step / double(buffer.splats.size() - 1), 0.02);
}

bool IsEmpty(const SplatBuffer& buffer) { return buffer.splats.empty() && buffer.groups.empty(); }

TEST(SplatBuffer, AnAlreadyCancelledTokenGivesAnEmptyBufferAtOnce) {
    const PointCloud cloud = Cloud(400000);
    const std::vector<std::uint16_t> multiplicity(cloud.Size(), 3);
    SplatBuffer built;
    const double full = cancel_testing::SecondsOf([&] { built = BuildSplatBuffer(cloud, multiplicity, 100, 2); });
    EXPECT_EQ(built.splats.size(), cloud.Size());
    SplatBuffer cancelled = built;
    const double seconds = cancel_testing::SecondsOf([&] {
        cancelled = BuildSplatBuffer(cloud, multiplicity, 100, 2, {}, {}, cancel_testing::CancelledToken());
    });
    EXPECT_TRUE(IsEmpty(cancelled));
    EXPECT_LT(seconds, 0.5 * full);
}

TEST(SplatBuffer, ATokenCancelledFromAnotherThreadGivesAnEmptyBufferEarly) {
    const PointCloud cloud = Cloud(4000000);
    const std::vector<std::uint16_t> multiplicity(cloud.Size(), 3);
    SplatBuffer buffer;
    const double full = cancel_testing::SecondsOf([&] { buffer = BuildSplatBuffer(cloud, multiplicity, 100, 2); });
    EXPECT_EQ(buffer.splats.size(), cloud.Size());
    const double cancelled = cancel_testing::SecondsCancelledAfter(std::chrono::milliseconds(20), [&](const CancelToken* token) {
        buffer = BuildSplatBuffer(cloud, multiplicity, 100, 2, {}, {}, token);
    });
    std::printf("splat buffer: %.3f s uncancelled, %.3f s cancelled after 20 ms\n", full, cancelled);
    EXPECT_TRUE(IsEmpty(buffer));
    EXPECT_LT(cancelled, 0.5 * full);
}

}  // namespace
}  // namespace lucent::spbr
