#include "lucent/pipelines/RenderPipeline.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/core.h>

#include <gtest/gtest.h>

#include "lucent/core/Random.h"
#include "lucent/render_cpu/StochasticRenderer.h"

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
    EXPECT_EQ(Validate(r).error(), "repeat: must lie in [1, 65536], got 0");
    r = {};
    r.fovYDegrees = 180;
    EXPECT_EQ(Validate(r).error(), "fov: must lie in (0, 180), got 180");
    r = {};
    r.width = 0;
    EXPECT_FALSE(Validate(r));
    r = {};
    r.light.direction.setZero();
    EXPECT_EQ(Validate(r).error(), "light: must be a non-zero direction");
    r = {};
    r.opacity = 1.0;
    EXPECT_EQ(Validate(r).error(), "opacity: must lie in (0, 1), got 1");
    r = {};
    r.kd = 2;
    EXPECT_EQ(Validate(r).error(), "kd: must lie in [0, 1], got 2");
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
    r.width = 80, r.height = 60, r.repeat = 10, r.kd = 0.8f, r.ka = 0.4f, r.opacity.reset();
    std::vector<std::string> notes;
    r.threads = 1;
    JobControl job;
    job.warn = [&](std::string_view w) { notes.emplace_back(w); };
    auto one = RenderCloud(Box(30000), r, job);
    r.threads = 2;
    auto two = RenderCloud(Box(30000), r);
    ASSERT_TRUE(one && two);
    EXPECT_EQ(one->image.rgb, two->image.rgb);
    // The box's one colour is set aside first (a note of its own), then the saturation.
    EXPECT_TRUE(std::any_of(notes.begin(), notes.end(), [](const std::string& n) { return n.find("saturates") != std::string::npos; }));
    EXPECT_EQ(one->report.points, 30000u);
    EXPECT_EQ(one->report.storedSplats, 30000u);  // natural density: every point once
}

TEST(RenderPipeline, OpacityControlRaisesTheDrawsOfASparseCloud) {
    RenderRequest r;
    r.width = 80, r.height = 60, r.repeat = 20, r.opacity.reset();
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
    auto cloud = PrepareCloud(Box(20000), r);
    ASSERT_TRUE(cloud);
    auto first = PrepareRender(*cloud, r);
    ASSERT_TRUE(first);
    LargeVector<float>& area = cloud->areaPerPoint;
    ASSERT_EQ(area.size(), cloud->cloud.Size());
    auto fresh = PrepareCloud(Box(20000), r);
    EXPECT_EQ(PrepareRender(*fresh, r)->report.draws, first->report.draws);  // same as without a cache

    // m = -L_R ln(1 - A) a / s: plant a so that m = 2 exactly at A = 0.5.
    const double s = first->frame.crossSection;
    std::fill(area.begin(), area.end(), float(2.0 * s / (-20.0 * std::log(0.5))));
    auto second = PrepareRender(*cloud, r);
    ASSERT_TRUE(second);
    EXPECT_NEAR(second->report.meanMultiplicity, 2.0, 1e-4);
    const double n = double(cloud->cloud.Size());
    EXPECT_NEAR(double(second->report.draws), 2.0 * n, 0.001 * n);
}

// The library's defaults are the CLI's: opacity control at 0.25, front light in view space.
TEST(RenderPipeline, AnotherLightOrBackgroundRendersFromThePreparedBufferAsAFreshRenderWould) {
    RenderRequest r;
    r.width = 96, r.height = 64, r.repeat = 8, r.threads = 2;
    auto cloud = PrepareCloud(Box(20000), r);
    ASSERT_TRUE(cloud);
    auto prepared = PrepareRender(*cloud, r);
    ASSERT_TRUE(prepared);
    RenderRequest other = r;
    other.light.direction = {0.6, -0.3, 0.7};
    other.light.space = shading::LightSpace::World;
    other.background = {0.2f, 0.3f, 0.4f};
    other.kd = 0.5f, other.ka = 0.5f;
    auto frame = FrameFor(*cloud, *prepared, other, prepared->report.camera);
    ASSERT_TRUE(frame);
    render_cpu::StochasticRenderer renderer(prepared->buffer);
    const ImageRGB reused = renderer.Render(*frame);
    auto fresh = RenderCloud(Box(20000), other);
    ASSERT_TRUE(fresh);
    EXPECT_EQ(reused.rgb, fresh->image.rgb);
    // ... and differs from the first light's image, so the light did change.
    EXPECT_NE(reused.rgb, renderer.Render(prepared->frame).rgb);
    other.kd = -1;
    EXPECT_FALSE(FrameFor(*cloud, *prepared, other, prepared->report.camera));
}

TEST(RenderPipeline, DefaultsAreThoseOfLucentRender) {
    const RenderRequest r;
    ASSERT_TRUE(r.opacity.has_value());
    EXPECT_EQ(*r.opacity, 0.25);
    EXPECT_EQ(r.light.space, shading::LightSpace::View);
    EXPECT_EQ(r.light.direction, Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(r.repeat, 100);
    EXPECT_EQ(r.width, 1024);
}

// Preparation consumes the caller's cloud and leaves the prepared one alone: two
// renders from one prepared cloud give the same image, and the points are those given.
TEST(RenderPipeline, PrepareRenderDoesNotChangeThePreparedCloud) {
    RenderRequest r;
    r.width = 40, r.height = 30, r.repeat = 6;
    auto cloud = PrepareCloud(Box(5000), r);
    ASSERT_TRUE(cloud);
    const std::vector<float> x(cloud->cloud.x.begin(), cloud->cloud.x.end());
    const std::vector<std::uint32_t> rgba(cloud->cloud.rgba.begin(), cloud->cloud.rgba.end());
    auto a = PrepareRender(*cloud, r);
    auto b = PrepareRender(*cloud, r);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(std::vector<float>(cloud->cloud.x.begin(), cloud->cloud.x.end()), x);
    EXPECT_EQ(std::vector<std::uint32_t>(cloud->cloud.rgba.begin(), cloud->cloud.rgba.end()), rgba);
    EXPECT_EQ(0, std::memcmp(a->buffer.splats.data(), b->buffer.splats.data(), a->buffer.MemoryBytes()));
}

// A cancelled job stops with "cancelled" and no image.
TEST(RenderPipeline, ACancelledJobFailsCleanly) {
    RenderRequest r;
    r.width = 40, r.height = 30, r.repeat = 6;
    CancelToken cancel;
    cancel.Cancel();
    JobControl job;
    job.cancel = &cancel;
    auto result = RenderCloud(Box(5000, /*normals=*/false), r, job);
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error(), "cancelled");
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
