#include "lucent/spbr/OpacityControl.h"

#include <cmath>
#include <numeric>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "../common/CancelTesting.h"
#include "../render_cpu/TestScenes.h"

namespace lucent::spbr {
namespace {

using render_cpu::testing::AddHorizontalRect;
using render_cpu::testing::MeanChannel;
using render_cpu::testing::TopDownOrtho;

// Both estimators: the count within R (R holding 64 points) and, where R holds fewer
// than 16, the 16 nearest neighbours (R holding 8 points forces it everywhere).
TEST(OpacityControl, AreaPerPointIsTheInverseDensity) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 40000, 0, 10, 0, 10, 0.f, PackRgb(255, 255, 255), 1);  // 400 / m^2
    for (int neighbours : {64, 8}) {
        const LargeVector<float> area = EstimateAreaPerPoint(cloud, neighbours);
        // Away from the edges, where the neighbourhood is cut off.
        double sum = 0;
        std::size_t count = 0;
        for (std::size_t i = 0; i < cloud.Size(); ++i)
            if (cloud.x[i] > 1 && cloud.x[i] < 9 && cloud.y[i] > 1 && cloud.y[i] < 9) sum += area[i], ++count;
        EXPECT_NEAR(sum / double(count), 1.0 / 400.0, 0.03 / 400.0) << neighbours << " neighbours";
    }
}

TEST(OpacityControl, MultiplicityHasTheExactExpectation) {
    const std::vector<float> area(100000, 0.002f);
    OpacityOptions o;
    o.opacity = 0.6, o.crossSection = 0.001, o.repeat = 50;
    const auto m = MultiplicitiesForOpacity(area, o);
    ASSERT_TRUE(m);
    const double expected = -50.0 * std::log(0.4) * 0.002 / 0.001;  // 91.6 -> capped at 50
    EXPECT_NEAR(m->mean, expected, 1e-6 * expected);
    EXPECT_EQ(m->capped, area.size());
    o.repeat = 200;  // now 366.5 is within reach? no: 2 * 200 * 0.916 = 366.5 > 200
    o.opacity = 0.2;  // -200 ln(0.8) * 2 = 89.26
    const auto m2 = MultiplicitiesForOpacity(area, o);
    const double mean = std::accumulate(m2->perPoint.begin(), m2->perPoint.end(), 0.0) / double(area.size());
    EXPECT_NEAR(mean, -200.0 * std::log(0.8) * 2.0, 0.01);
    EXPECT_EQ(m2->capped, 0u);
}

TEST(OpacityControl, RejectsOpacityOutsideTheOpenInterval) {
    const std::vector<float> area(10, 1.f);
    OpacityOptions o;
    o.crossSection = 1;
    o.opacity = 1.0;
    EXPECT_EQ(MultiplicitiesForOpacity(area, o).error(), "opacity: must lie in (0, 1), got 1");
    o.opacity = 0;
    EXPECT_FALSE(MultiplicitiesForOpacity(area, o));
}

// A scan is denser near the scanner: here the left half has 4x the density of the
// right. With --opacity both halves reach the target; without, they differ.
TEST(OpacityControl, RegionsOfDifferentDensityBothReachTheTarget) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 160000, -5, 0, -5, 5, 0.f, PackRgb(255, 255, 255), 1);
    AddHorizontalRect(cloud, 40000, 0, 5, -5, 5, 0.f, PackRgb(255, 255, 255), 2);
    FrameSettings f;
    f.camera = TopDownOrtho(12, 128);
    f.crossSection = DefaultCrossSection(f.camera, 1.0);
    f.shading.enabled = false;  // pixel value = coverage
    constexpr int kRepeat = 32;
    auto coverage = [&](const SplatBuffer& buffer) {
        render_cpu::StochasticRenderer renderer(buffer);
        const ImageRGB img = renderer.Render(f);
        // Pixels 16..60 lie on the dense half, 68..112 on the sparse one (x = -5..5 maps to 10.7..117.3).
        return std::pair{MeanChannel(img, 0, 16, 60, 16, 112), MeanChannel(img, 0, 68, 112, 16, 112)};
    };
    const auto plain = coverage(BuildSplatBuffer(cloud, {}, kRepeat, 3));
    EXPECT_GT(plain.first, plain.second + 0.2);

    for (double target : {0.3, 0.6}) {
        OpacityOptions o;
        o.opacity = target, o.crossSection = f.crossSection, o.repeat = kRepeat, o.seed = 3;
        const auto m = MultiplicitiesForOpacity(EstimateAreaPerPoint(cloud), o);
        ASSERT_TRUE(m);
        const auto controlled = coverage(BuildSplatBuffer(cloud, m->perPoint, kRepeat, 3));
        EXPECT_NEAR(controlled.first, target, 0.02) << "dense half, target " << target;
        EXPECT_NEAR(controlled.second, target, 0.02) << "sparse half, target " << target;
    }
}

// Planted areas: q = a -ln(1 - A) / f^2 decides the rung a point is short at.
TEST(OpacityControl, AutoPointSizeClimbsTheLadderByArea) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 1000, -4, 4, -4, 4, 0.f, PackRgb(255, 255, 255), 9);
    const camera::Camera cam = TopDownOrtho(10, 100);  // f = 0.1
    const double f2 = 0.01, perQ = f2 / -std::log(1 - 0.25);
    std::vector<float> area(cloud.Size(), float(0.5 * perQ));  // q = 0.5 everywhere: 1 px
    EXPECT_EQ(ChoosePointSize(cloud, area, cam, 0.25).pointSizePx, 1.0);
    // 20 points at q = 5 (short up to 2 px) hold 20 x 5 / (980 x 0.5 + 100) = 17% of the area.
    for (std::size_t i = 0; i < 20; ++i) area[i] = float(5 * perQ);
    PointSizeChoice c = ChoosePointSize(cloud, area, cam, 0.25);
    EXPECT_EQ(c.pointSizePx, 3.0);
    EXPECT_NEAR(c.shortAreaFraction[0], 100.0 / 590.0, 1e-4);
    EXPECT_EQ(c.shortAreaFraction[4], 0.0);
    // By count they are 2%; at a 20% tolerance 1 px passes.
    EXPECT_EQ(ChoosePointSize(cloud, area, cam, 0.25, 0.2).pointSizePx, 1.0);
    // A stray point claims at most what an 8 px point closes (q = 64), not its 10^6.
    std::fill(area.begin(), area.begin() + 20, float(0.5 * perQ));
    area[0] = float(1e6 * perQ);
    c = ChoosePointSize(cloud, area, cam, 0.25);
    EXPECT_NEAR(c.shortAreaFraction[7], 64.0 / (999 * 0.5 + 64), 1e-4);
    EXPECT_FALSE(c.reached);
    EXPECT_EQ(c.pointSizePx, 8.0);
    // Out of the image it does not count.
    cloud.x[0] = 100.f;
    EXPECT_EQ(ChoosePointSize(cloud, area, cam, 0.25).pointSizePx, 1.0);
}

// With a target per group, a point counts with its own group's opacity; hidden points
// and points at their natural density do not count at all.
TEST(OpacityControl, AutoPointSizeCountsEachPointWithItsGroupsTarget) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 1000, -4, 4, -4, 4, 0.f, PackRgb(255, 255, 255), 9);
    const camera::Camera cam = TopDownOrtho(10, 100);  // f = 0.1
    const double f2 = 0.01, perQ = f2 / -std::log(1 - 0.25);
    std::vector<float> area(cloud.Size(), float(0.5 * perQ));  // q = 0.5 at 0.25
    for (std::size_t i = 0; i < 20; ++i) area[i] = float(5 * perQ);  // q = 5: 3 px at 0.25 (above)
    std::vector<std::uint16_t> group(cloud.Size(), 1);
    for (std::size_t i = 0; i < 20; ++i) group[i] = 0;
    const std::optional<double> one[2] = {0.25, 0.25};
    const PointSizeChoice same = ChoosePointSize(cloud, area, group, one, cam);
    EXPECT_EQ(same.pointSizePx, 3.0);  // as with one target for all
    EXPECT_EQ(same.shortAreaFraction, ChoosePointSize(cloud, area, cam, 0.25).shortAreaFraction);
    for (const std::optional<double> off : {std::optional<double>(0.0), std::optional<double>()}) {
        const std::optional<double> targets[2] = {off, 0.25};  // the sparse 20 hidden, or at natural density
        EXPECT_EQ(ChoosePointSize(cloud, area, group, targets, cam).pointSizePx, 1.0);
    }
    // A lower target for the sparse ones: q = 5 ln(0.9) / ln(0.75) = 1.83, short at 1 and 1.25 px only.
    const std::optional<double> lower[2] = {0.1, 0.25};
    EXPECT_EQ(ChoosePointSize(cloud, area, group, lower, cam).pointSizePx, 1.5);
    const std::optional<double> none[2] = {std::nullopt, 0.0};
    EXPECT_EQ(ChoosePointSize(cloud, area, group, none, cam).pointSizePx, 1.0);
}

TEST(OpacityControl, Eq1MatchesItsDefinition) {
    EXPECT_NEAR(SpbrOpacity(1.0, 100.0, 69.0 * 10, 10), 1.0 - std::pow(0.99, 69.0), 1e-12);
    EXPECT_DOUBLE_EQ(SpbrOpacity(1.0, 4.0, 0.0, 10), 0.0);
}

// The values of a cancelled call are unspecified: only that it returns early is tested.
TEST(OpacityControl, AreaPerPointReturnsAtOnceWithAnAlreadyCancelledToken) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 400000, 0, 30, 0, 30, 0.f, PackRgb(255, 255, 255), 3);
    const double full = cancel_testing::SecondsOf([&] { EXPECT_EQ(EstimateAreaPerPoint(cloud).size(), cloud.Size()); });
    const double cancelled = cancel_testing::SecondsOf(
        [&] { (void)EstimateAreaPerPoint(cloud, 64, 0, {}, cancel_testing::CancelledToken()); });
    EXPECT_LT(cancelled, 0.5 * full);
}

TEST(OpacityControl, AreaPerPointStopsWhenCancelledFromAnotherThread) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 2000000, 0, 100, 0, 100, 0.f, PackRgb(255, 255, 255), 4);
    const double full = cancel_testing::SecondsOf([&] { (void)EstimateAreaPerPoint(cloud); });
    const double cancelled = cancel_testing::SecondsCancelledAfter(std::chrono::milliseconds(20), [&](const CancelToken* token) {
        (void)EstimateAreaPerPoint(cloud, 64, 0, {}, token);
    });
    std::printf("area per point: %.3f s uncancelled, %.3f s cancelled after 20 ms\n", full, cancelled);
    EXPECT_LT(cancelled, 0.5 * full);
}

}  // namespace
}  // namespace lucent::spbr
