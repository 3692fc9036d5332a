#include "lucent/render_gpu/GlRenderer.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "../render_cpu/TestScenes.h"
#include "GlTestContext.h"
#include "lucent/core/Random.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/render_cpu/StochasticRenderer.h"

namespace lucent::render_gpu {
namespace {

using spbr::FrameSettings;
using spbr::SplatBuffer;
using render_cpu::testing::AddHorizontalRect;
using render_cpu::testing::MeanColour;

double MeanAbsoluteDifference(const ImageRGB& a, const ImageRGB& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(double(a.rgb[i]) - double(b.rgb[i]));
    return sum / double(a.rgb.size());
}

// Largest difference of 16x16-pixel block means between two images (all channels).
double WorstBlockDifference(const ImageRGB& a, const ImageRGB& b, int block = 16) {
    double worst = 0;
    for (int y = 0; y + block <= a.height; y += block)
        for (int x = 0; x + block <= a.width; x += block)
            worst = std::max(worst, (MeanColour(a, x, x + block, y, y + block) -
                                     MeanColour(b, x, x + block, y, y + block)).cwiseAbs().maxCoeff());
    return worst;
}

// Two overlapping coloured planes at different heights (random normal signs, as PCA
// leaves them) and a tilted one, seen in perspective from an oblique viewpoint.
PointCloud LayeredScene() {
    PointCloud cloud;
    AddHorizontalRect(cloud, 120000, -4, 4, -4, 4, 0, PackRgb(230, 40, 40), 11, true);
    AddHorizontalRect(cloud, 60000, -2, 3, -3, 2, 1.5f, PackRgb(40, 200, 60), 12, true);
    Rng rng(13);
    const auto u = [&] { return rng.Uniform(-3.f, 3.f); };
    for (int i = 0; i < 60000; ++i) {  // a wall x = 2 + 0.3 z, normal about +x
        const float y = u(), z = 0.5f * (u() + 3.f);
        cloud.x.push_back(2.f + 0.3f * z), cloud.y.push_back(y), cloud.z.push_back(z);
        cloud.rgba.push_back(PackRgb(60, 80, 240));
        const Eigen::Vector3f n = Eigen::Vector3f(1, 0, -0.3f).normalized() * (i % 2 ? 1.f : -1.f);
        cloud.nx.push_back(n.x()), cloud.ny.push_back(n.y()), cloud.nz.push_back(n.z());
    }
    return cloud;
}

FrameSettings ObliqueFrame(int w, int h, double pointSizePx) {
    FrameSettings f;
    f.camera.eye = {-7, -9, 8}, f.camera.lookAt = {0, 0, 0.5}, f.camera.up = {0, 0, 1};
    f.camera.width = w, f.camera.height = h;
    f.shading.lightWorld = Eigen::Vector3f(0.3f, -0.5f, 1.f).normalized();
    f.shading.background = {0.1f, 0.1f, 0.2f};
    f.crossSection = spbr::DefaultCrossSection(f.camera, pointSizePx);
    return f;
}

ImageRGB RenderCpu(const SplatBuffer& buffer, const FrameSettings& f) {
    render_cpu::StochasticRenderer cpu(buffer);
    return cpu.Render(f);
}

// The converged GPU image agrees with the CPU renderer within the noise between two
// CPU renders that differ only in the seed of the splat sizes.
void ExpectGpuMatchesCpu(const SplatBuffer& buffer, const FrameSettings& f) {
    auto gpu = GlRenderer::Create(buffer);
    ASSERT_TRUE(gpu) << gpu.error();
    const ImageRGB gpuImage = (*gpu)->Render(f);
    const ImageRGB cpuImage = RenderCpu(buffer, f);
    FrameSettings other = f;
    other.seed = f.seed + 1000;
    const ImageRGB cpuOther = RenderCpu(buffer, other);
    ASSERT_EQ(gpuImage.width, cpuImage.width);
    ASSERT_EQ(gpuImage.height, cpuImage.height);

    const double noise = MeanAbsoluteDifference(cpuImage, cpuOther);
    const double gpuVsCpu = MeanAbsoluteDifference(gpuImage, cpuImage);
    EXPECT_LT(gpuVsCpu, 1.25 * noise + 2e-3) << "noise between CPU seeds " << noise;
    EXPECT_LT(WorstBlockDifference(gpuImage, cpuImage), 2.0 * WorstBlockDifference(cpuImage, cpuOther) + 0.01);
    const Eigen::Vector3d meanGpu = MeanColour(gpuImage, 0, f.camera.width, 0, f.camera.height);
    const Eigen::Vector3d meanCpu = MeanColour(cpuImage, 0, f.camera.width, 0, f.camera.height);
    EXPECT_LT((meanGpu - meanCpu).cwiseAbs().maxCoeff(), 0.004) << meanGpu.transpose() << " vs " << meanCpu.transpose();
}

TEST(GlRenderer, ConvergedPerspectiveImageMatchesTheCpuRenderer) {
    LUCENT_GL_CONTEXT_OR_SKIP(context);
    const SplatBuffer buffer = spbr::BuildSplatBuffer(LayeredScene(), {}, 32, 5);
    ExpectGpuMatchesCpu(buffer, ObliqueFrame(256, 192, 1.0));
}

TEST(GlRenderer, FractionalSplatSizesMatchTheCpuRenderer) {
    LUCENT_GL_CONTEXT_OR_SKIP(context);
    const SplatBuffer buffer = spbr::BuildSplatBuffer(LayeredScene(), {}, 24, 6);
    ExpectGpuMatchesCpu(buffer, ObliqueFrame(200, 160, 2.6));
}

TEST(GlRenderer, OrthographicImageWithMultiplicitiesMatchesTheCpuRenderer) {
    LUCENT_GL_CONTEXT_OR_SKIP(context);
    const PointCloud cloud = LayeredScene();
    std::vector<std::uint16_t> multiplicity(cloud.Size());
    for (std::size_t i = 0; i < multiplicity.size(); ++i) multiplicity[i] = std::uint16_t(i % 5);  // 0..4 of 20
    const SplatBuffer buffer = spbr::BuildSplatBuffer(cloud, multiplicity, 20, 7);
    FrameSettings f = ObliqueFrame(192, 192, 1.0);
    f.camera.orthographic = true;
    f.camera.orthoHeight = 12;
    f.crossSection = spbr::DefaultCrossSection(f.camera, 1.5);
    ExpectGpuMatchesCpu(buffer, f);
}

TEST(GlRenderer, UnshadedWhiteBackgroundMatchesTheCpuRenderer) {
    LUCENT_GL_CONTEXT_OR_SKIP(context);
    const SplatBuffer buffer = spbr::BuildSplatBuffer(LayeredScene(), {}, 40, 8);
    FrameSettings f = ObliqueFrame(160, 120, 1.0);
    f.shading.enabled = false;
    f.shading.background = {1, 1, 1};
    ExpectGpuMatchesCpu(buffer, f);
}

// An eye-facing plane in front of another: the near one must hide the far one in every
// subset it covers, so the far colour shows only through its gaps (depth test per subset).
TEST(GlRenderer, NearerPlaneHidesTheFartherInEachSubset) {
    LUCENT_GL_CONTEXT_OR_SKIP(context);
    PointCloud cloud;
    AddHorizontalRect(cloud, 400000, -5, 5, -5, 5, 0, PackRgb(255, 0, 0), 21);
    AddHorizontalRect(cloud, 400000, -5, 5, -5, 5, 1, PackRgb(0, 255, 0), 22);
    const SplatBuffer buffer = spbr::BuildSplatBuffer(cloud, {}, 50, 9);
    FrameSettings f;
    f.camera = render_cpu::testing::TopDownOrtho(8, 128);
    f.shading.enabled = false;
    f.crossSection = spbr::DefaultCrossSection(f.camera, 1.0);
    auto gpu = GlRenderer::Create(buffer);
    ASSERT_TRUE(gpu) << gpu.error();
    const ImageRGB image = (*gpu)->Render(f);
    const Eigen::Vector3d mean = MeanColour(image, 0, 128, 0, 128);
    const Eigen::Vector3d cpu = MeanColour(RenderCpu(buffer, f), 0, 128, 0, 128);
    // Green (near) covers a fraction c of the pixels in each subset; red shows only in its
    // gaps, (1 - c) c. Without a depth test per subset both would show c.
    const double c = mean.y();
    EXPECT_GT(c, 0.2);
    EXPECT_NEAR(mean.x(), (1 - c) * c, 0.01);
    EXPECT_NEAR(mean.x(), cpu.x(), 0.01);
    EXPECT_NEAR(mean.y(), cpu.y(), 0.01);
}

// `lucent view --headless` and `lucent render` for the same request (opacity control,
// world light, framing from the cloud): the same image within the noise of the seed.
TEST(GlRenderer, HeadlessRequestMatchesLucentRender) {
    LUCENT_GL_CONTEXT_OR_SKIP(context);
    pipelines::RenderRequest request;
    request.width = 192, request.height = 144, request.repeat = 24;
    request.opacity = 0.5;
    request.light = *shading::ParseLight("top", shading::LightSpace::World, Eigen::Vector3d::UnitZ());
    request.background = {0.2f, 0.2f, 0.2f};
    auto cpu = pipelines::RenderCloud(LayeredScene(), request);
    ASSERT_TRUE(cpu) << cpu.error();
    pipelines::RenderRequest other = request;
    other.seed = 77;
    auto cpuOther = pipelines::RenderCloud(LayeredScene(), other);
    ASSERT_TRUE(cpuOther) << cpuOther.error();
    auto cloud = pipelines::PrepareCloud(LayeredScene(), request);
    ASSERT_TRUE(cloud) << cloud.error();
    auto prepared = pipelines::PrepareRender(*cloud, request);
    ASSERT_TRUE(prepared) << prepared.error();
    EXPECT_GT(prepared->report.meanMultiplicity, 1.0);  // opacity control is at work
    auto gpu = GlRenderer::Create(prepared->buffer);
    ASSERT_TRUE(gpu) << gpu.error();
    const ImageRGB gpuImage = (*gpu)->Render(prepared->frame);
    const double noise = MeanAbsoluteDifference(cpu->image, cpuOther->image);
    EXPECT_LT(MeanAbsoluteDifference(gpuImage, cpu->image), 1.25 * noise + 2e-3) << "noise " << noise;
    const Eigen::Vector3d meanGpu = MeanColour(gpuImage, 0, 192, 0, 144);
    const Eigen::Vector3d meanCpu = MeanColour(cpu->image, 0, 192, 0, 144);
    EXPECT_LT((meanGpu - meanCpu).cwiseAbs().maxCoeff(), 0.005);
}

// `lucent view --headless` is RenderCloud on the GPU back end: the same image, bit for
// bit, as preparing the request and drawing it with a GlRenderer by hand.
TEST(GlRenderer, RenderCloudOnTheGpuBackEndIsTheGlRenderersImage) {
    pipelines::RenderRequest request;
    request.width = 96, request.height = 72, request.repeat = 12, request.pointSizePx = 1.5;
    request.backend = pipelines::Backend::Gpu;
    auto viaPipeline = pipelines::RenderCloud(LayeredScene(), request);  // makes and drops its own context
    LUCENT_GL_CONTEXT_OR_SKIP(context);
    ASSERT_TRUE(viaPipeline) << viaPipeline.error();
    EXPECT_NE(viaPipeline->report.renderer.find("(EGL "), std::string::npos);  // "<GL renderer> (EGL <platform>)"
    auto cloud = pipelines::PrepareCloud(LayeredScene(), request);
    ASSERT_TRUE(cloud) << cloud.error();
    auto prepared = pipelines::PrepareRender(*cloud, request);
    ASSERT_TRUE(prepared) << prepared.error();
    auto gpu = GlRenderer::Create(prepared->buffer);
    ASSERT_TRUE(gpu) << gpu.error();
    const ImageRGB byHand = (*gpu)->Render(prepared->frame);
    ASSERT_EQ(byHand.rgb.size(), viaPipeline->image.rgb.size());
    EXPECT_EQ(0, std::memcmp(byHand.rgb.data(), viaPipeline->image.rgb.data(), byHand.rgb.size() * sizeof(float)));
}

TEST(GlRenderer, ProgressiveSubsetsAddUpToTheFullRender) {
    LUCENT_GL_CONTEXT_OR_SKIP(context);
    const SplatBuffer buffer = spbr::BuildSplatBuffer(LayeredScene(), {}, 30, 10);
    const FrameSettings f = ObliqueFrame(128, 96, 1.0);
    auto gpu = GlRenderer::Create(buffer);
    ASSERT_TRUE(gpu) << gpu.error();
    GlRenderer& r = **gpu;
    r.Begin(f);
    const ImageRGB empty = r.Resolve();
    EXPECT_FLOAT_EQ(empty.At(5, 5).z(), 0.2f);  // nothing drawn: the background
    for (int first = 0; first < 30; first += 7) r.RenderSubsets(first, 7);
    EXPECT_EQ(r.SubsetsDone(), 30);
    const ImageRGB stepped = r.Resolve();
    const ImageRGB whole = r.Render(f);
    EXPECT_LT(MeanAbsoluteDifference(stepped, whole), 1e-6);
}

}  // namespace
}  // namespace lucent::render_gpu
