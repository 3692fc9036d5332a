// The paper's Tables 1 and 2 and Eq. 1, measured on rendered images rather than on the
// formulas: a uniformly sampled plane whose density gives alpha = 0.5 by Eq. 1,
// k_d = 1, k_a = 0, seen face-on.
#include <cmath>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "TestScenes.h"
#include "lucent/spbr/OpacityControl.h"

namespace lucent::render_cpu {

using spbr::FrameSettings;
using spbr::SplatBuffer;
using spbr::BuildSplatBuffer;
using spbr::DefaultCrossSection;
using spbr::SpbrOpacity;
namespace {

using testing::AddHorizontalRect;
using testing::MeanColour;
using testing::TopDownOrtho;

constexpr int kPixels = 128;
constexpr double kVisible = 12.0;      // world units across the image
constexpr float kHalfSide = 5.0f;      // the plane is 10 x 10
constexpr int kRepeat = 20;
// Interior pixels: the plane covers pixels whose centres lie within +-5 world units;
// stay two pixels inside.
constexpr int kInnerLo = int((kVisible / 2 - kHalfSide) / kVisible * kPixels) + 2;
constexpr int kInnerHi = kPixels - kInnerLo;

// Points needed on the 10 x 10 plane for opacity alpha under Eq. 1.
std::size_t PointsForOpacity(double alpha, double s) {
    const double area = 4.0 * kHalfSide * kHalfSide;
    return std::size_t(std::lround(double(kRepeat) * std::log(1.0 - alpha) / std::log(1.0 - s / area)));
}

struct PlaneRender {
    ImageRGB image;
    double s;
};

PlaneRender RenderPlane(double alpha, const Eigen::Vector3f& light, const Eigen::Vector3f& bg, float kd = 1.f,
                        float ka = 0.f, int repeat = kRepeat, std::shared_ptr<const ImageRGB> photo = nullptr) {
    FrameSettings f;
    f.backgroundImage = std::move(photo);
    f.camera = TopDownOrtho(kVisible, kPixels);
    f.crossSection = DefaultCrossSection(f.camera, 1.0);
    f.shading.kd = kd, f.shading.ka = ka;
    f.shading.background = bg;
    f.shading.lightWorld = light.normalized();
    PointCloud cloud;
    // C_org = (0.8, 0.6, 0.4) exactly in 8 bits; normals with random signs, as PCA gives.
    AddHorizontalRect(cloud, PointsForOpacity(alpha, f.crossSection), -kHalfSide, kHalfSide, -kHalfSide, kHalfSide,
                      0.f, PackRgb(204, 153, 102), 42, /*randomNormalSign=*/true);
    const SplatBuffer buffer = BuildSplatBuffer(cloud, {}, repeat, 7);
    StochasticRenderer renderer(buffer);
    return {renderer.Render(f), f.crossSection};
}

const Eigen::Vector3d kOrg(0.8, 0.6, 0.4);
// alpha is estimated from 20 subsets per pixel over ~10^4 pixels: the standard error of
// the mean is about 0.5 * sqrt(0.25 / 20 / 10^4) < 0.001 per channel. 0.006 is > 5 sigma.
constexpr double kTolerance = 0.006;

void ExpectColour(const ImageRGB& img, const Eigen::Vector3d& expected) {
    const Eigen::Vector3d mean = MeanColour(img, kInnerLo, kInnerHi, kInnerLo, kInnerHi);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(mean[ch], expected[ch], kTolerance) << "channel " << ch;
}

const Eigen::Vector3f kLightParallel(0, 0, 1);
const Eigen::Vector3f kLightHalf(float(std::sqrt(3.0) / 2), 0, 0.5f);  // L.n = 0.5
const Eigen::Vector3f kLightPerpendicular(1, 0, 0);

TEST(PaperTables, Table1BlackBackground) {
    const Eigen::Vector3f black(0, 0, 0);
    ExpectColour(RenderPlane(0.5, kLightParallel, black).image, 0.5 * kOrg);
    ExpectColour(RenderPlane(0.5, kLightHalf, black).image, 0.25 * kOrg);
    ExpectColour(RenderPlane(0.5, kLightPerpendicular, black).image, Eigen::Vector3d::Zero());
}

TEST(PaperTables, Table2ColouredBackground) {
    const Eigen::Vector3f bgF(0.2f, 0.4f, 1.0f);
    const Eigen::Vector3d bg = bgF.cast<double>();
    ExpectColour(RenderPlane(0.5, kLightParallel, bgF).image, (kOrg + bg) / 2);
    ExpectColour(RenderPlane(0.5, kLightHalf, bgF).image, (kOrg + 3 * bg) / 4);
    ExpectColour(RenderPlane(0.5, kLightPerpendicular, bgF).image, bg);
}

TEST(PaperTables, Table2WhiteBackground) {
    const Eigen::Vector3f white(1, 1, 1);
    ExpectColour(RenderPlane(0.5, kLightHalf, white).image, (kOrg + 3 * Eigen::Vector3d::Ones()) / 4);
}

// Table 2 over a photo: each pixel resolves Eq. 6 against its own C_bg. The image is affine
// in C_bg with the same points and draws, so per pixel it must be A + (W - A) x photo, A
// and W the renders over black and over white; and each row of Table 2 holds for the
// photo's colours, on average over the plane.
TEST(PaperTables, Table2HoldsPixelByPixelOverAPhoto) {
    auto photo = std::make_shared<ImageRGB>(kPixels, kPixels);
    Rng rng(17);
    for (float& v : photo->rgb) v = float(rng.Uniform(0.f, 1.f));
    const Eigen::Vector3f black(0, 0, 0), white(1, 1, 1);
    struct Row {
        Eigen::Vector3f light;
        double k;  // K: C = (K C_org + (1 - K) C_bg) at alpha 1; at alpha 0.5 half of it, half C_bg
    };
    for (const Row& row : {Row{kLightParallel, 1.0}, Row{kLightHalf, 0.5}, Row{kLightPerpendicular, 0.0}}) {
        const ImageRGB a = RenderPlane(0.5, row.light, black).image, w = RenderPlane(0.5, row.light, white).image;
        const ImageRGB p = RenderPlane(0.5, row.light, black, 1.f, 0.f, kRepeat, photo).image;
        double worst = 0;
        Eigen::Vector3d residual = Eigen::Vector3d::Zero();
        for (int y = 0; y < kPixels; ++y)
            for (int x = 0; x < kPixels; ++x)
                for (int ch = 0; ch < 3; ++ch) {
                    const double bg = photo->At(x, y)[ch];
                    const double affine = a.At(x, y)[ch] + (w.At(x, y)[ch] - a.At(x, y)[ch]) * bg;
                    worst = std::max(worst, std::abs(p.At(x, y)[ch] - affine));
                    if (row.k == 0.0) {
                        EXPECT_EQ(p.At(x, y)[ch], photo->At(x, y)[ch]);  // K = 0: the photo itself
                    }
                    const bool inner = x >= kInnerLo && x < kInnerHi && y >= kInnerLo && y < kInnerHi;
                    const double tableRow = 0.5 * (row.k * kOrg[ch] + (1 - row.k) * bg) + 0.5 * bg;
                    if (inner) residual[ch] += p.At(x, y)[ch] - tableRow;
                }
        EXPECT_LT(worst, 1e-4) << "K = " << row.k;  // 16-bit sums, rounded differently
        residual /= double((kInnerHi - kInnerLo) * (kInnerHi - kInnerLo));
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(residual[ch], 0.0, kTolerance) << "K = " << row.k << " channel " << ch;
    }
}

// Eq. 1: the fraction of subsets that cover a pixel, for several n / L_R.
TEST(PaperTables, Eq1OpacityFollowsPointCount) {
    for (double alpha : {0.1, 0.3, 0.5, 0.7, 0.9}) {
        // No shading: K = 1, white points on black, so a pixel's value is its coverage.
        FrameSettings f;
        f.camera = TopDownOrtho(kVisible, kPixels);
        f.crossSection = DefaultCrossSection(f.camera, 1.0);
        f.shading.enabled = false;
        PointCloud cloud;
        const std::size_t n = PointsForOpacity(alpha, f.crossSection);
        AddHorizontalRect(cloud, n, -kHalfSide, kHalfSide, -kHalfSide, kHalfSide, 0.f, PackRgb(255, 255, 255), 3);
        const SplatBuffer buffer = BuildSplatBuffer(cloud, {}, kRepeat, 11);
        StochasticRenderer renderer(buffer);
        const ImageRGB img = renderer.Render(f);
        const double predicted = SpbrOpacity(f.crossSection, 4.0 * kHalfSide * kHalfSide, double(n), kRepeat);
        EXPECT_NEAR(predicted, alpha, 1e-3);
        const double measured = MeanColour(img, kInnerLo, kInnerHi, kInnerLo, kInnerHi)[0];
        EXPECT_NEAR(measured, predicted, 0.006) << "n/L_R = " << double(n) / kRepeat;
    }
}

}  // namespace
}  // namespace lucent::render_cpu
