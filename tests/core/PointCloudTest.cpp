#include "lucent/core/PointCloud.h"

#include <gtest/gtest.h>

namespace lucent {
namespace {

PointCloud TwoPoints(Eigen::Vector3d origin) {
    PointCloud c;
    c.origin = origin;
    c.x = {0.f, 1.f}, c.y = {0.f, 2.f}, c.z = {0.f, 3.f};
    return c;
}

TEST(PointCloud, AppendRebasesOffsetsOntoTheFirstOrigin) {
    PointCloud a = TwoPoints({500000.0, 4000000.0, 100.0});
    PointCloud b = TwoPoints({500010.0, 4000000.5, 99.0});
    a.Append(b);
    ASSERT_EQ(a.Size(), 4u);
    EXPECT_FLOAT_EQ(a.x[2], 10.f);
    EXPECT_FLOAT_EQ(a.y[3], 2.5f);
    EXPECT_FLOAT_EQ(a.z[3], 2.f);
    EXPECT_DOUBLE_EQ(a.World(3).x(), 500011.0);
    EXPECT_TRUE(a.Validate());
}

TEST(PointCloud, AppendFillsColumnsOnlyOneSideHas) {
    PointCloud a = TwoPoints({0, 0, 0});
    a.rgba = {PackRgb(255, 0, 0), PackRgb(0, 255, 0)};
    PointCloud b = TwoPoints({0, 0, 0});
    b.nx = {1.f, 0.f}, b.ny = {0.f, 1.f}, b.nz = {0.f, 0.f};
    b.attributes.emplace_back("intensity", ScalarType::UInt16, 2);
    b.attributes[0].Set(1, 700);
    a.Append(b);
    ASSERT_TRUE(a.Validate());
    EXPECT_EQ(a.rgba[3], PackRgb(128, 128, 128));
    EXPECT_EQ(a.nx[0], 0.f);
    EXPECT_EQ(a.nx[2], 1.f);
    ASSERT_NE(a.FindAttribute("intensity"), nullptr);
    EXPECT_EQ(a.FindAttribute("intensity")->Get(0), 0.0);
    EXPECT_EQ(a.FindAttribute("intensity")->Get(3), 700.0);
}

TEST(PointCloud, ValidateNamesTheShortColumn) {
    PointCloud a = TwoPoints({0, 0, 0});
    a.attributes.emplace_back("classification", ScalarType::UInt8, 1);
    auto r = a.Validate();
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), "attribute 'classification' has 1 values for 2 points");
}

TEST(Attribute, SetClampsIntoTheColumnType) {
    Attribute a("classification", ScalarType::UInt8, 3);
    a.Set(0, 300.0), a.Set(1, -5.0), a.Set(2, 6.6);
    EXPECT_EQ(a.Get(0), 255.0);
    EXPECT_EQ(a.Get(1), 0.0);
    EXPECT_EQ(a.Get(2), 7.0);
    EXPECT_EQ(a.Type(), ScalarType::UInt8);
}

}  // namespace
}  // namespace lucent
