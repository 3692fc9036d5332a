// The defaults that make a first render of a scan right with no option: the point size
// (--point-size auto), the colour mode for constant columns, and clouds with no extent.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <gtest/gtest.h>

#include "../render_cpu/TestScenes.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::pipelines {
namespace {

using render_cpu::testing::AddHorizontalRect;
using render_cpu::testing::MeanChannel;

PointCloud Plane(std::size_t points) {
    scene::SceneOptions o;
    o.kind = scene::SceneKind::Plane, o.points = points, o.seed = 5, o.normals = true;
    return *scene::GenerateScene(o);
}

// The target is the opacity of a surface seen face-on (Eq. 1), so the camera looks
// straight down; everything else (opacity, point size, L_R) is the default.
RenderRequest FaceOn(int pixels) {
    RenderRequest r;
    r.width = r.height = pixels;
    r.eye = Eigen::Vector3d(0, 0, 20), r.lookAt = Eigen::Vector3d(0, 0, 0), r.up = Eigen::Vector3d(0, 1, 0);
    r.orthographic = true, r.orthoHeight = 12;  // the 10 m plane over pixels 85..938
    r.shading = false;                         // pixel = coverage x the plane's grey (200)
    r.threads = 2;
    return r;
}

double InteriorOpacity(const ImageRGB& image) {
    const int n = image.width, lo = n * 3 / 10, hi = n * 7 / 10;  // well inside the plane
    return MeanChannel(image, 0, lo, hi, lo, hi) / (200.0 / 255.0);
}

// 20k points on 10 m x 10 m at 1024^2: 0.005 m^2 per point against pixels of 1.4e-4
// m^2, so at 1 px one point per subset covers 1 - exp(-0.0275) of a pixel: a point
// would need 10 times L_R subsets. Auto must close it.
TEST(RenderDefaults, ASparsePlaneReachesTheTargetOpacityWithNoOption) {
    std::vector<std::string> notes;
    JobControl job;
    job.warn = [&](std::string_view w) { notes.emplace_back(w); };
    job.note = job.warn;
    auto result = RenderCloud(Plane(20000), FaceOn(1024), job);
    ASSERT_TRUE(result) << result.error();
    // q = 13.7 px^2 per point in the interior, so 4 px would close it; the points
    // within R of the edges (their neighbourhoods cut in half, up to twice the area)
    // carry more than 1% of the area, so 6 px.
    EXPECT_EQ(result->report.pointSizePx, 6.0);
    const double opacity = InteriorOpacity(result->image);
    std::printf("sparse plane: point size %g px, interior opacity %.4f\n", result->report.pointSizePx, opacity);
    EXPECT_NEAR(opacity, 0.25, 0.03);
    ASSERT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) { return n.starts_with("point size 6 px (auto: "); }));

    RenderRequest one = FaceOn(1024);
    one.pointSizePx = 1;  // a given number wins, and the plane stays far below the target
    auto thin = RenderCloud(Plane(20000), one);
    ASSERT_TRUE(thin);
    EXPECT_EQ(thin->report.pointSizePx, 1.0);
    EXPECT_LT(InteriorOpacity(thin->image), 0.05);
}

// Targets per input: auto measures each point against its own group's target and
// density. One target for both inputs is one group, the render of a single target.
TEST(RenderDefaults, AutoPointSizeWithATargetPerInput) {
    RenderRequest r = FaceOn(1024);
    r.inputOpacity = {0.25, 0.25};
    auto same = RenderCloud(Plane(20000), r, {}, {10000, 20000});
    ASSERT_TRUE(same) << same.error();
    EXPECT_EQ(same->report.pointSizePx, 6.0);
    std::vector<std::string> notes;
    JobControl job;
    job.warn = [&](std::string_view w) { notes.emplace_back(w); };
    job.note = job.warn;
    r.inputOpacity = {0.25, 0.1};
    auto two = RenderCloud(Plane(20000), r, job, {10000, 20000});
    ASSERT_TRUE(two) << two.error();
    EXPECT_GT(two->report.pointSizePx, 1.0);
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [&](const std::string& n) {
        return n.starts_with(fmt::format("point size {} px (auto: ", two->report.pointSizePx)) &&
               n.find("their target opacity") != std::string::npos;
    }));
    std::printf("two inputs at 0.25 and 0.1: point size %g px\n", two->report.pointSizePx);
}

// Where 1 px closes the surface the image is the one a given 1 gives, bit for bit.
TEST(RenderDefaults, ADenseCloudKeepsOnePixelPoints) {
    RenderRequest r = FaceOn(128);
    auto autoSize = RenderCloud(Plane(200000), r);
    r.pointSizePx = 1;
    auto given = RenderCloud(Plane(200000), r);
    ASSERT_TRUE(autoSize && given);
    EXPECT_EQ(autoSize->report.pointSizePx, 1.0);
    EXPECT_EQ(autoSize->image.rgb, given->image.rgb);
}

TEST(RenderDefaults, NaturalDensityKeepsOnePixelPoints) {
    RenderRequest r = FaceOn(256);
    r.opacity.reset();
    auto result = RenderCloud(Plane(20000), r);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->report.pointSizePx, 1.0);
}

// The image's command states the size auto chose, so it reproduces the image whatever
// a later auto would choose.
TEST(RenderDefaults, TheEquivalentCommandStatesTheChosenPointSize) {
    RenderRequest r = FaceOn(256);
    r.repeat = 8;
    auto result = RenderCloud(Plane(20000), r);
    ASSERT_TRUE(result);
    const auto described = DescribeRender(r, result->report);
    const auto command = std::find_if(described.begin(), described.end(), [](const auto& kv) { return kv.first == "lucent:command"; });
    ASSERT_NE(command, described.end());
    EXPECT_GT(result->report.pointSizePx, 1.0);
    EXPECT_NE(command->second.find(fmt::format("--point-size {} ", result->report.pointSizePx)), std::string::npos)
        << command->second;
    EXPECT_NE(EquivalentOptions(r, result->report.camera).find("--point-size auto"), std::string::npos);
}

// Half of the area sparse, the other half dense: the sparse half's points carry half
// the area although they are a fifth of the points, so auto grows the points.
TEST(RenderDefaults, AutoWeighsPointsByTheirAreaNotTheirCount) {
    PointCloud c;
    AddHorizontalRect(c, 160000, -5, 0, -5, 5, 0.f, PackRgb(200, 200, 200), 1);
    AddHorizontalRect(c, 8000, 0, 5, -5, 5, 0.f, PackRgb(200, 200, 200), 2);
    auto result = RenderCloud(std::move(c), FaceOn(512));
    ASSERT_TRUE(result);
    EXPECT_GT(result->report.pointSizePx, 1.0);
    const ImageRGB& img = result->image;  // the sparse half: x = 0..5 on pixels 256..469
    EXPECT_NEAR(MeanChannel(img, 0, 300, 440, 100, 412) / (200.0 / 255.0), 0.25, 0.03);
    EXPECT_NEAR(MeanChannel(img, 0, 70, 210, 100, 412) / (200.0 / 255.0), 0.25, 0.03);
}

std::size_t LitPixels(const ImageRGB& image, float atLeast) {
    std::size_t lit = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) lit += image.At(x, y).x() >= atLeast;
    return lit;
}

// One point, or many in one place: framed in a 1-unit cube, drawn in every subset, at
// the ladder's largest side (8 px): an 8 x 8 dot of the point's own grey (no normal:
// k_a x 200 = 60 of 255).
TEST(RenderDefaults, OnePointIsVisible) {
    for (std::size_t copies : {1, 50}) {
        PointCloud c;
        c.origin = {500000.0, 4200000.0, 30.0};
        for (std::size_t i = 0; i < copies; ++i) c.x.push_back(1.5f), c.y.push_back(2.f), c.z.push_back(0.25f);
        RenderRequest r;
        r.width = r.height = 256, r.repeat = 20;
        auto result = RenderCloud(std::move(c), r);
        ASSERT_TRUE(result) << result.error();
        EXPECT_EQ(result->report.pointSizePx, 8.0);
        EXPECT_NEAR((result->report.camera.lookAt - Eigen::Vector3d(500001.5, 4200002.0, 30.25)).norm(), 0, 1e-6);
        EXPECT_GT(result->report.camera.LookAtDistance(), 0.5);
        EXPECT_GE(LitPixels(result->image, 50.f / 255.f), 49u) << copies << " copies";
    }
}

// A cloud given directly (no LoadScene) is judged as one input.
TEST(RenderDefaults, AConstantColourIsSetAsideForTheDefaultMode) {
    auto colourOf = [](PointCloud c, std::optional<ColourMode> mode = {}) {
        RenderRequest r;
        r.width = r.height = 64, r.repeat = 4, r.colour = mode;
        auto result = RenderCloud(std::move(c), r);
        EXPECT_TRUE(result) << result.error();
        return result ? result->report.colour : ColourMode::Rgb;
    };
    PointCloud black = Plane(5000);
    std::fill(black.rgba.begin(), black.rgba.end(), PackRgb(0, 0, 0));
    EXPECT_EQ(colourOf(black), ColourMode::Uniform);
    EXPECT_EQ(colourOf(black, ColourMode::Rgb), ColourMode::Rgb);  // a given mode is obeyed

    PointCloud bright = black;
    bright.attributes.emplace_back("intensity", ScalarType::UInt16, bright.Size());
    for (std::size_t i = 0; i < bright.Size(); ++i) bright.attributes.back().Set(i, 65535);
    EXPECT_EQ(colourOf(bright), ColourMode::Uniform);
    bright.attributes.back().Set(7, 1000);
    EXPECT_EQ(colourOf(bright), ColourMode::Intensity);

    PointCloud grey = black;  // R = G = B at every point, varying: a greyscale scan
    for (std::size_t i = 0; i < grey.Size(); ++i) {
        const auto g = std::uint8_t(i % 256);
        grey.rgba[i] = PackRgb(g, g, g);
    }
    EXPECT_EQ(colourOf(grey), ColourMode::Rgb);
}

}  // namespace
}  // namespace lucent::pipelines
