#include "lucent/shading/Shading.h"

#include <gtest/gtest.h>

namespace lucent::shading {
namespace {

const Eigen::Vector3f kOrg(0.8f, 0.6f, 0.4f);
const Eigen::Vector3f kBg(0.1f, 0.3f, 0.9f);

// Tables 1 and 2 (alpha = 0.5, k_d = 1, k_a = 0) at the level of the formulas: C_shaded
// from Eqs. 6-7 and C_transp = alpha C_shaded + (1 - alpha) C_bg (Eq. 4).
Eigen::Vector3f Transparent(float alpha, float lDotN, const Eigen::Vector3f& bg) {
    const Eigen::Vector3f shaded = ShadeColour(LambertK(1.f, 0.f, lDotN), kOrg, bg);
    return alpha * shaded + (1.f - alpha) * bg;
}

TEST(Shading, Table1BlackBackground) {
    const Eigen::Vector3f black(0, 0, 0);
    EXPECT_TRUE(ShadeColour(LambertK(1, 0, 1.f), kOrg, black).isApprox(kOrg));
    EXPECT_TRUE(Transparent(0.5f, 1.f, black).isApprox(0.5f * kOrg));
    EXPECT_TRUE(ShadeColour(LambertK(1, 0, 0.5f), kOrg, black).isApprox(0.5f * kOrg));
    EXPECT_TRUE(Transparent(0.5f, 0.5f, black).isApprox(0.25f * kOrg));
    EXPECT_TRUE(Transparent(0.5f, 0.f, black).isZero());
}

TEST(Shading, Table2GeneralBackground) {
    EXPECT_TRUE(Transparent(0.5f, 1.f, kBg).isApprox((kOrg + kBg) / 2));
    EXPECT_TRUE(ShadeColour(LambertK(1, 0, 0.5f), kOrg, kBg).isApprox((kOrg + kBg) / 2));
    EXPECT_TRUE(Transparent(0.5f, 0.5f, kBg).isApprox((kOrg + 3 * kBg) / 4));
    EXPECT_TRUE(Transparent(0.5f, 0.f, kBg).isApprox(kBg));
}

TEST(Shading, KClampsAndIgnoresBackFacingLight) {
    EXPECT_FLOAT_EQ(LambertK(0.7f, 0.3f, -0.8f), 0.3f);
    EXPECT_FLOAT_EQ(LambertK(0.9f, 0.5f, 1.f), 1.f);
    EXPECT_FLOAT_EQ(LambertK(0.7f, 0.3f, 0.5f), 0.65f);
}

TEST(Shading, OnBlackEq6IsTheLambertModelOfEq3) {
    // Eq. 3: k_d max(0, L.n) C_org + k_a C_org, when k_d + k_a <= 1 no channel clips.
    for (float lDotN : {-0.3f, 0.f, 0.25f, 0.7f, 1.f}) {
        const Eigen::Vector3f eq3 = 0.6f * std::max(0.f, lDotN) * kOrg + 0.2f * kOrg;
        EXPECT_TRUE(ShadeColour(LambertK(0.6f, 0.2f, lDotN), kOrg, Eigen::Vector3f::Zero()).isApprox(eq3));
    }
}

TEST(Shading, CoefficientsOutsideTheUnitIntervalAreErrors) {
    EXPECT_EQ(ValidateCoefficients(1.2f, 0.f).error(), "kd: must lie in [0, 1], got 1.2");
    EXPECT_EQ(ValidateCoefficients(0.5f, -0.1f).error(), "ka: must lie in [0, 1], got -0.1");
    EXPECT_EQ(*ValidateCoefficients(0.7f, 0.3f), "");
    EXPECT_NE(ValidateCoefficients(0.8f, 0.3f)->find("saturates"), std::string::npos);
}

TEST(Shading, ParsesBackgroundColours) {
    EXPECT_TRUE(ParseColour("white")->isApprox(Eigen::Vector3f(1, 1, 1)));
    EXPECT_TRUE(ParseColour("#ff8000")->isApprox(Eigen::Vector3f(1, 128.f / 255, 0)));
    EXPECT_TRUE(ParseColour("0.25,0.5,1")->isApprox(Eigen::Vector3f(0.25f, 0.5f, 1)));
    EXPECT_EQ(ParseColour("0.5,1.5,0").error(), "bg: components are floats in [0, 1], got 1.5");
    EXPECT_FALSE(ParseColour("#12345"));
    EXPECT_FALSE(ParseColour("grey"));
    EXPECT_FALSE(ParseColour("1,2"));
}

}  // namespace
}  // namespace lucent::shading
