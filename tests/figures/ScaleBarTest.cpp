// The scale bar: 1-2-5 lengths, and a bar drawn exactly as long as its length in pixels.
#include <gtest/gtest.h>

#include "lucent/figures/ScaleBar.h"

namespace lucent::figures {
namespace {

TEST(ScaleBar, ChoosesTheLongestOneTwoFiveLengthThatFits) {
    const LinearUnit m;
    ScaleBarLength b = ChooseScaleBar(0.01, 256, m);  // 2.56 m fit
    EXPECT_DOUBLE_EQ(b.units, 2);
    EXPECT_NEAR(b.pixels, 200, 1e-9);
    EXPECT_EQ(b.segments, 4);
    EXPECT_EQ(b.label, "2 m");
    b = ChooseScaleBar(0.01, 600, m);
    EXPECT_DOUBLE_EQ(b.units, 5);
    EXPECT_EQ(b.segments, 5);
    b = ChooseScaleBar(0.5, 150, m);  // 75 m fit
    EXPECT_DOUBLE_EQ(b.units, 50);
    b = ChooseScaleBar(0.001, 150, m);  // 0.15 m fit
    EXPECT_DOUBLE_EQ(b.units, 0.1);
    EXPECT_EQ(b.label, "0.1 m");
}

TEST(ScaleBar, DrawsTheBarAtItsLengthInWhiteOnBlack) {
    ImageRGB image(400, 300);
    MapScale scale;
    scale.worldPerPixel = 0.01;  // 100 px fit in a quarter of 400: 1 m, 5 segments of 20 px
    DrawScaleBar(image, scale, std::nullopt, {0, 0, 0});
    // font = max(10, 300 / 40) = 10: margin 10, bar 5 px high from y = 285 to 290, an
    // outline one pixel outside it. Segments 0, 2, 4 white, 1 and 3 black.
    const int y = 287;
    for (int k = 0; k < 5; ++k)
        for (int x = 10 + 20 * k + 1; x < 10 + 20 * k + 19; ++x)
            EXPECT_EQ(image.At(x, y).x(), k % 2 == 0 ? 1.f : 0.f) << "segment " << k << " x " << x;
    EXPECT_EQ(image.At(9, y).x(), 1.f);    // the outline, left
    EXPECT_EQ(image.At(110, y).x(), 1.f);  // and right, just past the 100 px
    EXPECT_EQ(image.At(10 + 30, 284).x(), 1.f);  // top edge over a black segment
    for (int x = 112; x < 400; ++x) EXPECT_EQ(image.At(x, y).x(), 0.f) << x;  // nothing past the bar on its row
}

}  // namespace
}  // namespace lucent::figures
