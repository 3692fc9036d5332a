#include "lucent/pipelines/RenderPipeline.h"

#include <cmath>

#include <fmt/core.h>

#include <gtest/gtest.h>

#include "lucent/core/Random.h"

namespace lucent::pipelines {
namespace {

// A 4 x 2 x 1 box surface, offset to UTM-like coordinates.
PointCloud Box(std::size_t n, bool normals = true) {
    PointCloud c;
    c.origin = {500000.0, 4200000.0, 30.0};
    Rng rng(3);
    const auto u = [&] { return rng.Uniform(0.f, 1.f); };
    for (std::size_t i = 0; i < n; ++i) {
        const int face = int(i % 6);
        float p[3] = {4 * u(), 2 * u(), u()};
        const int axis = face / 2;
        const float size[3] = {4, 2, 1};
        p[axis] = face % 2 ? size[axis] : 0.f;
        c.x.push_back(p[0]), c.y.push_back(p[1]), c.z.push_back(p[2]);
        c.rgba.push_back(PackRgb(200, 150, 100));
        if (normals) {
            c.nx.push_back(axis == 0 ? 1.f : 0.f), c.ny.push_back(axis == 1 ? 1.f : 0.f),
                c.nz.push_back(axis == 2 ? 1.f : 0.f);
        }
    }
    return c;
}

TEST(RenderPipeline, DefaultCameraLooksAtTheBulkOfTheCloud) {
    RenderRequest r;
    const camera::Camera c = ResolveCamera(r, Box(60000));
    EXPECT_NEAR(c.lookAt.x(), 500002.0, 0.05);
    EXPECT_NEAR(c.lookAt.y(), 4200001.0, 0.05);
    EXPECT_NEAR(c.lookAt.z(), 30.5, 0.05);
    EXPECT_GT(c.eye.z(), 31.0);  // above
}

TEST(RenderPipeline, LookAtAloneKeepsTheViewingDirection) {
    RenderRequest r;
    const PointCloud box = Box(6000);
    const camera::Camera base = ResolveCamera(r, box);
    r.lookAt = Eigen::Vector3d(500000.0, 4200000.0, 30.0);
    const camera::Camera moved = ResolveCamera(r, box);
    EXPECT_TRUE((moved.eye - moved.lookAt).isApprox(base.eye - base.lookAt));
}

TEST(RenderPipeline, RejectsBadOptionsByName) {
    RenderRequest r;
    r.repeat = 0;
    EXPECT_EQ(Validate(r).error(), "--repeat must lie in [1, 65536], got 0");
    r = {};
    r.fovYDegrees = 180;
    EXPECT_EQ(Validate(r).error(), "--fov must lie in (0, 180), got 180");
    r = {};
    r.width = 0;
    EXPECT_FALSE(Validate(r));
    r = {};
    r.light = "sideways";
    EXPECT_FALSE(Validate(r));
}

TEST(RenderPipeline, EquivalentOptionsPinTheCamera) {
    RenderRequest r;
    r.width = 64, r.height = 48, r.repeat = 8;
    const camera::Camera c = ResolveCamera(r, Box(6000));
    const std::string options = EquivalentOptions(r, c);
    EXPECT_NE(options.find("--size 64x48 --repeat 8"), std::string::npos);
    EXPECT_NE(options.find(fmt::format("--eye {:.9g},", c.eye.x())), std::string::npos) << options;
    EXPECT_NE(options.find("--light front --light-space view"), std::string::npos);
}

TEST(RenderPipeline, RendersTheSameImageForAnyThreadCountAndWarnsAboutSaturation) {
    RenderRequest r;
    r.width = 80, r.height = 60, r.repeat = 10, r.kd = 0.8f, r.ka = 0.4f;
    std::vector<std::string> notes;
    r.threads = 1;
    auto one = RenderCloud(Box(30000), r, [&](std::string_view w) { notes.emplace_back(w); });
    r.threads = 2;
    auto two = RenderCloud(Box(30000), r);
    ASSERT_TRUE(one && two);
    EXPECT_EQ(one->image.rgb, two->image.rgb);
    ASSERT_FALSE(notes.empty());
    EXPECT_NE(notes[0].find("saturates"), std::string::npos);
    EXPECT_EQ(one->report.points, 30000u);
    EXPECT_EQ(one->report.storedSplats, 30000u);  // natural density: every point once
}

TEST(RenderPipeline, OpacityControlRaisesTheDrawsOfASparseCloud) {
    RenderRequest r;
    r.width = 80, r.height = 60, r.repeat = 20;
    auto natural = RenderCloud(Box(20000), r);
    r.opacity = 0.5;
    auto controlled = RenderCloud(Box(20000), r);
    ASSERT_TRUE(natural && controlled);
    EXPECT_EQ(natural->report.draws, 20000u);
    EXPECT_GT(controlled->report.draws, 3 * natural->report.draws);
    EXPECT_GT(controlled->report.meanMultiplicity, 3.0);
}

// The viewer keeps the density estimate across rebuilds: a second preparation with
// another opacity reuses it (here a planted one) instead of estimating again.
TEST(RenderPipeline, ReusesACachedDensityEstimate) {
    RenderRequest r;
    r.width = 80, r.height = 60, r.repeat = 20, r.opacity = 0.5;
    PointCloud cloud = Box(20000);
    std::vector<float> area;
    auto first = PrepareRender(cloud, r, {}, {}, &area);
    ASSERT_TRUE(first);
    ASSERT_EQ(area.size(), cloud.Size());
    PointCloud fresh = Box(20000);
    EXPECT_EQ(PrepareRender(fresh, r)->report.draws, first->report.draws);  // same as without a cache

    // m = -L_R ln(1 - A) a / s: plant a so that m = 2 exactly at A = 0.5.
    const double s = first->frame.crossSection;
    std::fill(area.begin(), area.end(), float(2.0 * s / (-20.0 * std::log(0.5))));
    auto second = PrepareRender(cloud, r, {}, {}, &area);
    ASSERT_TRUE(second);
    EXPECT_NEAR(second->report.meanMultiplicity, 2.0, 1e-4);
    EXPECT_NEAR(double(second->report.draws), 2.0 * double(cloud.Size()), 0.001 * double(cloud.Size()));
}

TEST(RenderPipeline, EstimatesNormalsForACloudWithout) {
    RenderRequest r;
    r.width = 40, r.height = 30, r.repeat = 4;
    auto result = RenderCloud(Box(20000, /*normals=*/false), r);
    ASSERT_TRUE(result);
    EXPECT_TRUE(result->report.estimatedNormals);
}

}  // namespace
}  // namespace lucent::pipelines
