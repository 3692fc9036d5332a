#include "lucent/core/Colourize.h"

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

TEST(Colourize, ParsesModeNames) {
    EXPECT_EQ(*ParseColourMode("class"), ColourMode::Class);
    auto bad = ParseColourMode("rainbow");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error(), "color: expected rgb, intensity, height, class or uniform, got 'rainbow'");
}

}  // namespace
}  // namespace lucent
