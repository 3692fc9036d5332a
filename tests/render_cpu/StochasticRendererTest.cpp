#include "lucent/render_cpu/StochasticRenderer.h"

#include <cmath>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "../common/CancelTesting.h"
#include "TestScenes.h"

namespace lucent::render_cpu {

using spbr::FrameSettings;
using spbr::SplatBuffer;
using spbr::BuildSplatBuffer;
using spbr::DefaultCrossSection;
namespace {

using testing::AddHorizontalRect;
using testing::MeanColour;
using testing::TopDownOrtho;

const std::uint32_t kWhite = PackRgb(255, 255, 255);

camera::Camera Perspective(Eigen::Vector3d eye, Eigen::Vector3d lookAt, int w, int h, Eigen::Vector3d up = {0, 0, 1}) {
    camera::Camera c;
    c.eye = eye, c.lookAt = lookAt, c.up = up;
    c.width = w, c.height = h;
    return c;
}

ImageRGB Render(const PointCloud& cloud, FrameSettings f, int repeat, std::uint64_t seed = 5) {
    if (f.crossSection == 0) f.crossSection = DefaultCrossSection(f.camera, 1.0);
    const SplatBuffer buffer = BuildSplatBuffer(cloud, {}, repeat, seed);
    StochasticRenderer renderer(buffer);
    return renderer.Render(f);
}

// Two coloured floors, one above the other, `perFloor` points each, normals of random sign.
PointCloud TwoFloors(std::size_t perFloor) {
    PointCloud cloud;
    AddHorizontalRect(cloud, perFloor, -5, 5, -5, 5, 0.f, PackRgb(200, 100, 50), 1, true);
    AddHorizontalRect(cloud, perFloor, -3, 3, -3, 3, 2.f, PackRgb(50, 100, 200), 2, true);
    return cloud;
}

// Eq. 2 with a view-space light: the same plane seen from above and from below shades
// the same, although half its normals point each way.
TEST(StochasticRenderer, PlaneShadesTheSameFromEitherSideUnderAViewLight) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 200000, -5, 5, -5, 5, 0, kWhite, 1, /*randomNormalSign=*/true);
    double means[2];
    for (int side = 0; side < 2; ++side) {
        FrameSettings f;
        f.camera = TopDownOrtho(12, 96, side == 0 ? 10.0 : -10.0);
        // "front" in view space, slightly tilted so that L.n = 0.8 from both sides.
        const Eigen::Vector3d lightView(0.6, 0, 0.8);
        f.shading.lightWorld = (f.camera.ViewFromWorld().transpose() * lightView).cast<float>();
        f.shading.kd = 1, f.shading.ka = 0;
        means[side] = MeanColour(Render(cloud, f, 10), 20, 76, 20, 76)[0];
    }
    EXPECT_GT(means[0], 0.2);
    EXPECT_NEAR(means[0], means[1], 0.01);
}

// Without the flip half the points would face away and render at K = k_a: the mean
// equals that of a plane whose normals all agree.
TEST(StochasticRenderer, FlippedNormalsShadeLikeConsistentOnes) {
    PointCloud random, consistent;
    AddHorizontalRect(random, 100000, -5, 5, -5, 5, 0, kWhite, 9, true);
    AddHorizontalRect(consistent, 100000, -5, 5, -5, 5, 0, kWhite, 9, false);
    FrameSettings f;
    f.camera = TopDownOrtho(12, 96);
    f.shading.lightWorld = {0, 0, 1};
    const double a = MeanColour(Render(random, f, 10), 20, 76, 20, 76)[0];
    const double b = MeanColour(Render(consistent, f, 10), 20, 76, 20, 76)[0];
    EXPECT_GT(a, 0.7);
    EXPECT_NEAR(a, b, 0.005);
}

// Fig. 5a: two parallel floors, the eye between them, world light from below: the
// upper floor (whose eye-facing normal points down, along L) is bright, the lower floor
// dim; the reverse with the light from above.
TEST(StochasticRenderer, Fig5aLightFromBelowHighlightsTheUpperFloor) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 300000, -20, 20, -20, 20, 0.f, kWhite, 1, true);
    AddHorizontalRect(cloud, 300000, -20, 20, -20, 20, 3.f, kWhite, 2, true);
    FrameSettings f;
    f.camera = Perspective({0, -15, 1.5}, {0, 0, 1.5}, 160, 120);
    f.camera.fovYDegrees = 60;
    for (int fromBelow = 1; fromBelow >= 0; --fromBelow) {
        f.shading.lightWorld = {0, 0, fromBelow ? -1.f : 1.f};
        const ImageRGB img = Render(cloud, f, 20);
        const double upper = MeanColour(img, 20, 140, 5, 45)[0];    // top of the image: the ceiling
        const double lower = MeanColour(img, 20, 140, 75, 115)[0];  // bottom: the floor
        if (fromBelow) {
            EXPECT_GT(upper, 2.5 * lower) << "upper " << upper << " lower " << lower;
        } else {
            EXPECT_GT(lower, 2.5 * upper) << "upper " << upper << " lower " << lower;
        }
    }
}

// Fig. 8: a roof under a world light from above is visible from above and nearly
// vanishes from below (K drops from k_d + k_a to k_a).
TEST(StochasticRenderer, Fig8RoofVanishesWhenSeenFromBelow) {
    PointCloud roof;
    AddHorizontalRect(roof, 200000, -5, 5, -5, 5, 0.f, kWhite, 4, true);
    FrameSettings f;
    f.shading.lightWorld = {0, 0, 1};
    f.shading.kd = 0.9f, f.shading.ka = 0.1f;
    f.camera = Perspective({0.5, 0.5, 8}, {0, 0, 0}, 96, 96, {0, 1, 0});
    const double above = MeanColour(Render(roof, f, 10), 30, 66, 30, 66)[0];
    f.camera = Perspective({0.5, 0.5, -8}, {0, 0, 0}, 96, 96, {0, 1, 0});
    const double below = MeanColour(Render(roof, f, 10), 30, 66, 30, 66)[0];
    EXPECT_GT(above, 0.2);
    EXPECT_NEAR(below / above, 0.1, 0.02);  // k_a / (k_d + k_a), light exactly along n
}

TEST(StochasticRenderer, SameSeedSameImageForAnyThreadCount) {
    const PointCloud cloud = TwoFloors(50000);
    FrameSettings f;
    f.camera = Perspective({4, -9, 7}, {0, 0, 1}, 120, 90);
    f.crossSection = DefaultCrossSection(f.camera, 1.7);  // fractional sizes: random k
    f.shading.lightWorld = Eigen::Vector3f(0.3f, -0.5f, 0.8f).normalized();
    ImageRGB images[3];
    for (int t = 1; t <= 3; ++t) {
        f.threads = t;
        images[t - 1] = Render(cloud, f, 16);
    }
    EXPECT_EQ(images[0].rgb, images[1].rgb);
    EXPECT_EQ(images[0].rgb, images[2].rgb);
}

// E[k^2] = a^2: isolated points far apart cover a^2 pixels each on average.
TEST(StochasticRenderer, SplatsCoverTheirExpectedArea) {
    PointCloud cloud;
    const int grid = 40;
    for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j) {
            cloud.x.push_back(-5.f + 10.f * (float(i) + 0.5f) / grid);
            cloud.y.push_back(-5.f + 10.f * (float(j) + 0.5f) / grid);
            cloud.z.push_back(0.f);
            cloud.rgba.push_back(kWhite);
        }
    for (double side : {0.6, 1.0, 1.5, 2.5}) {
        FrameSettings f;
        f.camera = TopDownOrtho(10, 400);  // 40 px between points: no overlaps
        f.crossSection = DefaultCrossSection(f.camera, side);
        f.shading.enabled = false;
        const ImageRGB img = Render(cloud, f, 1);
        double covered = 0;
        for (std::size_t i = 0; i < img.rgb.size(); i += 3) covered += img.rgb[i];
        EXPECT_NEAR(covered / (grid * grid), side * side, 0.06 * side * side) << "side " << side;
    }
}

TEST(StochasticRenderer, PointsWithoutNormalGetAmbientOnly) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 100000, -5, 5, -5, 5, 0.f, kWhite, 1);
    std::fill(cloud.nz.begin(), cloud.nz.end(), 0.f);
    FrameSettings f;
    f.camera = TopDownOrtho(6, 32);
    f.crossSection = DefaultCrossSection(f.camera, 3.0);  // opaque: every pixel covered
    f.shading.kd = 0.7f, f.shading.ka = 0.3f;
    const ImageRGB img = Render(cloud, f, 1);
    EXPECT_NEAR(img.At(16, 16)[0], 0.3f, 1e-4);
    f.shading.enabled = false;
    EXPECT_NEAR(Render(cloud, f, 1).At(16, 16)[0], 1.f, 1e-4);
}

TEST(StochasticRenderer, NearerPointsWinTheDepthTest) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 100000, -5, 5, -5, 5, 0.f, PackRgb(255, 0, 0), 1);
    AddHorizontalRect(cloud, 100000, -5, 5, -5, 5, 1.f, PackRgb(0, 0, 255), 2);
    FrameSettings f;
    f.camera = TopDownOrtho(6, 32);
    f.crossSection = DefaultCrossSection(f.camera, 3.0);
    f.shading.enabled = false;
    const SplatBuffer buffer = BuildSplatBuffer(cloud, {}, 1, 1);
    const ImageRGB img = RenderOpaque(buffer, f);
    EXPECT_TRUE(img.At(16, 16).isApprox(Eigen::Vector3f(0, 0, 1)));
    StochasticRenderer renderer(buffer);
    EXPECT_EQ(renderer.Render(f).rgb, img.rgb);  // L_R = 1 is the opaque image
}

// A plane drawn in 12 subsets, for the progressive and cancelled renders.
struct TwelveSubsetPlane {
    FrameSettings frame;
    SplatBuffer buffer;
    TwelveSubsetPlane() {
        PointCloud cloud;
        AddHorizontalRect(cloud, 60000, -5, 5, -5, 5, 0.f, PackRgb(10, 200, 90), 1, true);
        frame.camera = TopDownOrtho(12, 64);
        frame.crossSection = DefaultCrossSection(frame.camera, 1.3);
        buffer = BuildSplatBuffer(cloud, {}, 12, 3);
    }
};

TEST(StochasticRenderer, ProgressiveSubsetsAddUpToTheFullImage) {
    const TwelveSubsetPlane scene;
    const FrameSettings& f = scene.frame;
    const SplatBuffer& buffer = scene.buffer;
    StochasticRenderer full(buffer), steps(buffer);
    const ImageRGB whole = full.Render(f);
    steps.Begin(f);
    for (int j = 0; j < 12; j += 5) steps.RenderSubsets(j, 5);
    EXPECT_EQ(steps.SubsetsDone(), 12);
    EXPECT_EQ(steps.Resolve().rgb, whole.rgb);
}

// The rasterizer is a matter of speed only: forced either way, the renderer gives the
// same image, for points drawn in one subset each (natural density, where the automatic
// choice is the layer rasterizer) and in several, in one call or in steps.
TEST(StochasticRenderer, BothRasterizersGiveTheSameImage) {
    const PointCloud cloud = TwoFloors(40000);
    FrameSettings f;
    f.camera = Perspective({4, -9, 7}, {0, 0, 1}, 130, 90);
    f.crossSection = DefaultCrossSection(f.camera, 1.7);
    f.shading.lightWorld = Eigen::Vector3f(0.3f, -0.5f, 0.8f).normalized();
    f.threads = 2;
    std::vector<std::uint16_t> several(cloud.Size());
    for (std::size_t i = 0; i < several.size(); ++i) several[i] = std::uint16_t(i % 5);
    for (const bool natural : {true, false}) {
        const SplatBuffer buffer = BuildSplatBuffer(cloud, natural ? std::span<const std::uint16_t>{} : several, 16, 5);
        StochasticRenderer automatic(buffer), tiled(buffer), layers(buffer);
        tiled.UseRasterizer(RasterizerChoice::Tiled);
        layers.UseRasterizer(RasterizerChoice::Layers);
        const ImageRGB reference = tiled.Render(f);
        EXPECT_EQ(layers.Render(f).rgb, reference.rgb) << natural;
        EXPECT_EQ(automatic.Render(f).rgb, reference.rgb) << natural;
        EXPECT_EQ(layers.Stats().pixelWrites, tiled.Stats().pixelWrites) << natural;
        layers.Begin(f);
        for (int j = 0; j < 16; j += 3) layers.RenderSubsets(j, 3);
        EXPECT_EQ(layers.Resolve().rgb, reference.rgb) << natural;
    }
}

// A cancelled call counts none of its subsets: SubsetsDone and the drawn set stay as the
// calls before it left them.
TEST(StochasticRenderer, AnAlreadyCancelledTokenCountsNoSubsets) {
    const TwelveSubsetPlane scene;
    const FrameSettings& f = scene.frame;
    const SplatBuffer& buffer = scene.buffer;
    StochasticRenderer renderer(buffer);
    renderer.Begin(f);
    renderer.RenderSubsets(0, 5);
    const std::vector<bool> drawn = renderer.Sums().drawn;
    renderer.RenderSubsets(5, 7, {}, cancel_testing::CancelledToken());
    EXPECT_EQ(renderer.SubsetsDone(), 5);
    EXPECT_EQ(renderer.Sums().drawn, drawn);
    (void)renderer.Render(f, {}, cancel_testing::CancelledToken());
    EXPECT_EQ(renderer.SubsetsDone(), 0);
    // The next Begin starts afresh: the image is the uncancelled one.
    StochasticRenderer fresh(buffer);
    EXPECT_EQ(renderer.Render(f).rgb, fresh.Render(f).rgb);
    EXPECT_EQ(renderer.SubsetsDone(), 12);
}

TEST(StochasticRenderer, ATokenCancelledFromAnotherThreadStopsALargeRender) {
    PointCloud cloud;
    AddHorizontalRect(cloud, 2000000, -5, 5, -5, 5, 0.f, PackRgb(10, 200, 90), 1, true);
    FrameSettings f;
    f.camera = TopDownOrtho(12, 1024);
    f.crossSection = DefaultCrossSection(f.camera, 2.0);
    // Each point in 10 of the 100 subsets: 20M draws, two batches of the rasterizer.
    const std::vector<std::uint16_t> multiplicity(cloud.Size(), 10);
    const SplatBuffer buffer = BuildSplatBuffer(cloud, multiplicity, 100, 3);
    StochasticRenderer renderer(buffer);
    const double full = cancel_testing::SecondsOf([&] { (void)renderer.Render(f); });
    EXPECT_EQ(renderer.SubsetsDone(), 100);
    const double cancelled = cancel_testing::SecondsCancelledAfter(std::chrono::milliseconds(20), [&](const CancelToken* token) {
        (void)renderer.Render(f, {}, token);
    });
    std::printf("render: %.3f s uncancelled, %.3f s cancelled after 20 ms\n", full, cancelled);
    EXPECT_EQ(renderer.SubsetsDone(), 0);
    EXPECT_LT(cancelled, 0.5 * full);
    const double already = cancel_testing::SecondsOf([&] { (void)renderer.Render(f, {}, cancel_testing::CancelledToken()); });
    EXPECT_EQ(renderer.SubsetsDone(), 0);
    EXPECT_LT(already, 0.5 * full);
}

}  // namespace
}  // namespace lucent::render_cpu
