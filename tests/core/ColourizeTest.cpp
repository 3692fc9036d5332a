#include "lucent/core/Colourize.h"

#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace lucent {
namespace {

PointCloud Ramp(std::size_t n) {
    PointCloud c;
    for (std::size_t i = 0; i < n; ++i) c.x.push_back(0.f), c.y.push_back(0.f), c.z.push_back(float(i));
    return c;
}

TEST(Colourize, DefaultsToRgbThenIntensityThenUniformSkippingAllZeroColumns) {
    PointCloud c = Ramp(3);
    EXPECT_EQ(DefaultColourMode(c), ColourMode::Uniform);
    c.attributes.emplace_back("intensity", ScalarType::UInt16, 3);
    EXPECT_EQ(DefaultColourMode(c), ColourMode::Uniform);  // all zero: nothing to see
    c.attributes.back().Set(1, 40);
    EXPECT_EQ(DefaultColourMode(c), ColourMode::Intensity);
    c.rgba.assign(3, PackRgb(0, 0, 0));
    EXPECT_EQ(DefaultColourMode(c), ColourMode::Intensity);  // all black RGB: not a colour
    c.rgba[2] = PackRgb(1, 2, 3);
    EXPECT_EQ(DefaultColourMode(c), ColourMode::Rgb);
}

// Constant columns (zeros, or intensity 65535 everywhere) are not colour; greyscale is.
TEST(Colourize, DefaultSetsAsideConstantColumns) {
    PointCloud c = Ramp(4);
    c.rgba.assign(4, PackRgb(7, 7, 7));
    c.attributes.emplace_back("intensity", ScalarType::UInt16, 4);
    for (std::size_t i = 0; i < 4; ++i) c.attributes.back().Set(i, 65535);
    EXPECT_EQ(DefaultColourMode(c), ColourMode::Uniform);
    EXPECT_EQ(ConstantColumnsNote(MeasureColour(c)), "rgb is (7,7,7) at every point and intensity is 65535 at every point");
    c.rgba[3] = PackRgb(9, 9, 9);
    EXPECT_EQ(DefaultColourMode(c), ColourMode::Rgb);
    EXPECT_EQ(ConstantColumnsNote(MeasureColour(c)), "");
}

// The statistics of parts merge into exactly those of the whole.
TEST(Colourize, ColourStatsOfPartsMergeIntoTheWhole) {
    PointCloud c = Ramp(10);
    c.attributes.emplace_back("intensity", ScalarType::Float32, 10);
    for (std::size_t i = 0; i < 10; ++i) {
        c.rgba.push_back(PackRgb(std::uint8_t(i), std::uint8_t(20 - i), 3));
        c.attributes.back().Set(i, 0.5 * double(i));
    }
    ColourStats parts = MeasureColour(c, 0, 3);
    parts.Merge(MeasureColour(c, 3, 4));
    parts.Merge(MeasureColour(c, 7, 100));  // clamped to the cloud
    const ColourStats whole = MeasureColour(c);
    EXPECT_EQ(parts.points, whole.points);
    EXPECT_EQ(parts.rgbMin, whole.rgbMin);
    EXPECT_EQ(parts.rgbMax, whole.rgbMax);
    EXPECT_EQ(parts.intensityMin, whole.intensityMin);
    EXPECT_EQ(parts.intensityMax, whole.intensityMax);
    EXPECT_EQ(whole.rgbMax, (std::array<std::uint8_t, 3>{9, 20, 3}));
}

TEST(Colourize, StretchesIntensityBetweenPercentilesSoOutliersDoNotDarkenTheRest) {
    PointCloud c = Ramp(1000);
    Attribute a("intensity", ScalarType::UInt16, 1000);
    for (std::size_t i = 0; i < 1000; ++i) a.Set(i, double(i));
    a.Set(999, 65535);  // one specular return
    c.attributes.push_back(a);
    ASSERT_TRUE(Colourize(c, ColourMode::Intensity));
    EXPECT_EQ(Red(c.rgba[0]), 0);
    EXPECT_EQ(Red(c.rgba[999]), 255);
    EXPECT_NEAR(Red(c.rgba[500]), 128, 3);  // mid value mid grey despite the outlier
    EXPECT_EQ(Red(c.rgba[500]), Blue(c.rgba[500]));
}

TEST(Colourize, MapsHeightThroughViridis) {
    PointCloud c = Ramp(1000);
    ASSERT_TRUE(Colourize(c, ColourMode::Height));
    EXPECT_EQ(c.rgba[0], PackRgb(68, 1, 84));       // viridis' dark end
    EXPECT_EQ(c.rgba[999], PackRgb(253, 231, 37));  // and its yellow end
}

TEST(Colourize, PaintsAsprsClasses) {
    PointCloud c = Ramp(3);
    Attribute a("classification", ScalarType::UInt8, 3);
    a.Set(0, 2), a.Set(1, 6), a.Set(2, 200);
    c.attributes.push_back(a);
    ASSERT_TRUE(Colourize(c, ColourMode::Class));
    EXPECT_EQ(c.rgba[0], PackRgb(160, 110, 60));
    EXPECT_EQ(c.rgba[1], PackRgb(220, 90, 60));
    EXPECT_EQ(c.rgba[2], PackRgb(128, 128, 128));
}

TEST(Colourize, FailsWithoutTheColumnTheModeNeeds) {
    PointCloud c = Ramp(2);
    auto r = Colourize(c, ColourMode::Intensity);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), "no intensity column to colour by");
    EXPECT_FALSE(Colourize(c, ColourMode::Rgb));
    EXPECT_FALSE(Colourize(c, ColourMode::Class));
    ASSERT_TRUE(Colourize(c, ColourMode::Uniform, PackRgb(9, 9, 9)));
    EXPECT_EQ(c.rgba, (std::vector<std::uint32_t>{PackRgb(9, 9, 9), PackRgb(9, 9, 9)}));
}

// A cloud coloured block by block in the range of the whole cloud's sample (every
// ColourSampleStep-th point) gets the colours Colourize gives the whole at once.
TEST(Colourize, BlocksColouredInTheWholeCloudsRangeMatchTheWhole) {
    const std::size_t n = 250007;  // a step of 2, and blocks that do not start on it
    PointCloud whole;
    whole.attributes.emplace_back("intensity", ScalarType::Float32, n);
    for (std::size_t i = 0; i < n; ++i) {
        const float t = float((i * 7919) % 1000) / 1000.f;
        whole.x.push_back(t), whole.y.push_back(1.f - t), whole.z.push_back(t * t * 30.f);
        // Outliers and a non-finite value, which the percentiles leave out.
        whole.attributes.back().Set(i, i % 5000 == 0 ? 1e6 : i == 8 ? std::nan("") : double(t * t) * 400.0);
    }
    ASSERT_EQ(ColourSampleStep(n), 2u);
    const Eigen::Vector3d up(0.2, -0.3, 0.9);
    for (const ColourMode mode : {ColourMode::Intensity, ColourMode::Height}) {
        PointCloud expected = whole;
        ASSERT_TRUE(Colourize(expected, mode, PackRgb(200, 200, 200), up).has_value());
        std::vector<double> sample;
        const Eigen::Vector3f u = up.normalized().cast<float>();
        for (std::size_t i = 0; i < n; i += ColourSampleStep(n))
            sample.push_back(mode == ColourMode::Intensity ? whole.attributes[0].Get(i)
                                                           : double(HeightAlong(u, whole.x[i], whole.y[i], whole.z[i])));
        const ColourRange range = ColourRangeOf(sample);
        EXPECT_LT(range.lo, range.hi);
        std::vector<std::uint32_t> blocks;
        for (std::size_t first = 0; first < n; first += 30001) {
            const std::size_t m = std::min<std::size_t>(30001, n - first);
            PointCloud block;
            block.x.assign(whole.x.begin() + first, whole.x.begin() + first + m);
            block.y.assign(whole.y.begin() + first, whole.y.begin() + first + m);
            block.z.assign(whole.z.begin() + first, whole.z.begin() + first + m);
            block.attributes.emplace_back("intensity", ScalarType::Float32, m);
            for (std::size_t i = 0; i < m; ++i) block.attributes[0].Set(i, whole.attributes[0].Get(first + i));
            ASSERT_TRUE(ColourizeInRange(block, mode, range, PackRgb(200, 200, 200), up).has_value());
            blocks.insert(blocks.end(), block.rgba.begin(), block.rgba.end());
        }
        EXPECT_EQ(blocks, expected.rgba) << Name(mode);
        EXPECT_GT(std::set<std::uint32_t>(blocks.begin(), blocks.end()).size(), 50u) << Name(mode);
    }
    // No finite value: [0, 1]; one value: a unit span from it.
    EXPECT_EQ(ColourRangeOf({std::nan("")}).hi, 1.0);
    EXPECT_EQ(ColourRangeOf({5.0, 5.0}).lo, 5.0);
    EXPECT_EQ(ColourRangeOf({5.0, 5.0}).hi, 6.0);
}

TEST(Colourize, ParsesModeNames) {
    EXPECT_EQ(*ParseColourMode("class"), ColourMode::Class);
    auto bad = ParseColourMode("rainbow");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error(), "color: expected rgb, intensity, height, class or uniform, got 'rainbow'");
}

}  // namespace
}  // namespace lucent
