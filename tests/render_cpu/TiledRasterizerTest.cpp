// Both CPU rasterizers (tiled, and layer by layer) against the definition of SPBR drawing:
// each layer drawn point by point into one image-sized depth buffer, in buffer order. The
// per-pixel integer sums must agree exactly, for splats crossing tile edges, capped splats
// near the eye, points behind the eye or off screen, image sizes that are not multiples of
// the tile, several batches, any thread count, and (between the two) the sums of K a
// per-pixel background needs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include <gtest/gtest.h>
#include <omp.h>

#include "lucent/core/Random.h"
#include "lucent/render_cpu/LayerRasterizer.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/render_cpu/TiledRasterizer.h"

namespace lucent::render_cpu {

using spbr::FrameSettings;
using spbr::SplatBuffer;
using spbr::BuildSplatBuffer;
using spbr::DefaultCrossSection;
using spbr::MakeSplatConstants;
using spbr::SplatConstants;
using spbr::kColourScale;
using spbr::Splat;
namespace {

// n points in a 2 x 2 x 2 box at the origin, random colours and normals (some zero).
PointCloud RandomCloud(std::size_t n, std::uint64_t seed) {
    PointCloud cloud;
    Rng rng(seed);
    const auto u = [&] { return rng.Uniform(-1.f, 1.f); };
    for (std::size_t i = 0; i < n; ++i) {
        cloud.x.push_back(u()), cloud.y.push_back(u()), cloud.z.push_back(u());
        cloud.rgba.push_back(rng.Below(0x1000000) | 0xFF000000u);
        Eigen::Vector3f nrm{u(), u(), u()};
        if (i % 17 == 0) nrm.setZero();
        else nrm.normalize();
        cloud.nx.push_back(nrm.x()), cloud.ny.push_back(nrm.y()), cloud.nz.push_back(nrm.z());
    }
    return cloud;
}

// The shaded colour of one splat by Eqs. 2, 6 and 7, 16 bits per channel packed in 48
// bits; `toPoint` is the point minus the eye.
std::uint64_t ShadedColour(const Splat& p, const Eigen::Vector3f& toPoint, const SplatConstants& c) {
    float k = 1.f;
    if (c.shade) {
        if (p.n[0] == 0 && p.n[1] == 0 && p.n[2] == 0) {
            k = c.ka;  // no normal
        } else {
            const Eigen::Vector3f n(float(p.n[0]), float(p.n[1]), float(p.n[2]));
            const float facing = c.proj.orthographic ? n.dot(c.proj.forward) : n.dot(toPoint);
            const float lDotN = (facing > 0.f ? -1.f : 1.f) * c.light.dot(n) * (1.f / 32767.f);
            k = shading::LambertK(c.kd, c.ka, lDotN);
        }
    }
    const Eigen::Vector3f org(float(Red(p.rgba)), float(Green(p.rgba)), float(Blue(p.rgba)));
    const Eigen::Vector3f col = shading::ShadeColour(k, org * (1.f / 255.f), c.background);
    auto q = [](float v) { return std::uint64_t(std::clamp(v, 0.f, 1.f) * kColourScale + 0.5f); };
    return q(col.x()) | q(col.y()) << 16 | q(col.z()) << 32;
}

// Sums in row-major order: R, G, B, layers covering, per pixel.
using Sums = std::vector<std::uint64_t>;

Sums ReferenceSums(const SplatBuffer& buffer, const SplatConstants& c, const std::vector<Layer>& layers) {
    const std::size_t pixels = std::size_t(c.width) * std::size_t(c.height);
    Sums sums(pixels * 4, 0);
    std::vector<float> depth(pixels);
    std::vector<std::uint64_t> colour(pixels);
    const auto& pr = c.proj;
    for (const Layer& layer : layers) {
        std::fill(depth.begin(), depth.end(), std::numeric_limits<float>::infinity());
        for (const IndexRange& r : layer.ranges)
            for (std::size_t i = r.begin; i < r.end; ++i) {
                const Splat& p = buffer.splats[i];
                const Eigen::Vector3f d = Eigen::Vector3f(p.x, p.y, p.z) - pr.eye;
                const float z = d.dot(pr.forward);
                float sx, sy, a;
                if (pr.orthographic) {
                    sx = pr.cx + pr.pxPerWorld * d.dot(pr.right);
                    sy = pr.cy - pr.pxPerWorld * d.dot(pr.up);
                    a = c.sideScale;
                } else {
                    if (z <= c.nearDepth) continue;
                    const float inv = 1.f / z;
                    sx = pr.cx + pr.focalPx * d.dot(pr.right) * inv;
                    sy = pr.cy - pr.focalPx * d.dot(pr.up) * inv;
                    a = c.sideScale * inv;
                }
                const float reach = float(c.maxSplat);
                if (!(sx > -reach && sy > -reach && sx < float(c.width) + reach && sy < float(c.height) + reach))
                    continue;
                // Side floor(a) or floor(a) + 1 with E[k^2] = a^2, from the splat's draw in this subset.
                int k = c.maxSplat;
                if (a < float(c.maxSplat)) {
                    const float lo = std::floor(a);
                    const float pHigh = (a * a - lo * lo) / (2.f * lo + 1.f);
                    k = int(lo) + (spbr::SplatSizeDraw(c.seed, layer.subset)(p.drawKey) < pHigh ? 1 : 0);
                }
                const int x0 = int(std::floor(sx - 0.5f * float(k) + 0.5f));
                const int y0 = int(std::floor(sy - 0.5f * float(k) + 0.5f));
                for (int y = std::max(y0, 0); y < std::min(y0 + k, c.height); ++y)
                    for (int x = std::max(x0, 0); x < std::min(x0 + k, c.width); ++x) {
                        const std::size_t px = std::size_t(y) * std::size_t(c.width) + std::size_t(x);
                        if (z < depth[px]) {
                            depth[px] = z;
                            colour[px] = ShadedColour(p, d, c);
                        }
                    }
            }
        for (std::size_t px = 0; px < pixels; ++px) {
            if (depth[px] == std::numeric_limits<float>::infinity()) continue;
            for (int ch = 0; ch < 3; ++ch) sums[px * 4 + std::size_t(ch)] += (colour[px] >> (16 * ch)) & 0xFFFF;
            sums[px * 4 + 3] += 1;
        }
    }
    return sums;
}

Sums TiledSumsRowMajor(const TiledSums& tiled) {
    Sums sums(std::size_t(tiled.Width()) * std::size_t(tiled.Height()) * 4, 0);
    for (int y = 0; y < tiled.Height(); ++y)
        tiled.ForEachPixelOfRow(y, [&](std::size_t px, const std::uint32_t* s) {
            if (s)
                for (int v = 0; v < 4; ++v) sums[px * 4 + std::size_t(v)] = s[v];
        });
    return sums;
}

struct Case {
    SplatBuffer buffer;
    FrameSettings frame;
    std::vector<Layer> layers;
};

// 20000 points, L_R = 10 subsets, multiplicities 0..10 (so subsets wrap around), seen
// from inside the box's corner region so some points are behind the eye or very near it.
Case MakeCase(bool orthographic, int width, int height, double pointSizePx) {
    Case k;
    const PointCloud cloud = RandomCloud(20000, 7);
    std::vector<std::uint16_t> multiplicity(cloud.Size());
    Rng rng(3);
    for (auto& m : multiplicity) m = std::uint16_t(rng.Below(11));
    k.buffer = BuildSplatBuffer(cloud, multiplicity, 10, 5);
    camera::Camera& cam = k.frame.camera;
    cam.eye = {0.6, -0.9, 0.7}, cam.lookAt = {-0.2, 0.3, -0.1}, cam.up = {0, 0, 1};
    cam.fovYDegrees = 60, cam.width = width, cam.height = height;
    cam.orthographic = orthographic, cam.orthoHeight = 1.5;
    k.frame.crossSection = DefaultCrossSection(cam, pointSizePx);
    k.frame.maxSplatPx = 24;
    k.frame.shading.lightWorld = Eigen::Vector3f(0.3f, -0.5f, 0.8f).normalized();
    k.frame.shading.kd = 0.7f, k.frame.shading.ka = 0.2f;
    k.frame.seed = 11;
    for (int j = 0; j < k.buffer.repeat; ++j) {
        Layer& layer = k.layers.emplace_back();
        layer.subset = j;
        k.buffer.ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) { layer.ranges.push_back({b, e}); });
    }
    return k;
}

Sums Tiled(const Case& k, int threads, std::size_t batchDraws = TiledRasterizer::kDefaultBatchDraws) {
    const SplatConstants c = MakeSplatConstants(k.buffer, k.frame);
    TiledSums sums;
    sums.Reset(c.width, c.height);
    TiledRasterizer rasterizer(batchDraws);
    RasterStats stats;
    rasterizer.Draw(k.buffer, c, k.layers, threads, sums, stats);
    EXPECT_EQ(stats.draws, k.buffer.DrawCount());
    return TiledSumsRowMajor(sums);
}

Sums Layered(const Case& k, int threads) {
    const SplatConstants c = MakeSplatConstants(k.buffer, k.frame);
    TiledSums sums;
    sums.Reset(c.width, c.height);
    LayerRasterizer rasterizer;
    RasterStats stats;
    rasterizer.Draw(k.buffer, c, k.layers, threads, sums, stats);
    EXPECT_EQ(stats.draws, k.buffer.DrawCount());
    return TiledSumsRowMajor(sums);
}

std::size_t Covered(const Sums& s) {
    std::size_t n = 0;
    for (std::size_t px = 0; px * 4 < s.size(); ++px) n += s[px * 4 + 3] > 0;
    return n;
}

TEST(TiledRasterizer, PerspectiveSumsEqualTheDefinition) {
    const Case k = MakeCase(false, 200, 130, 3.0);
    const Sums reference = ReferenceSums(k.buffer, MakeSplatConstants(k.buffer, k.frame), k.layers);
    ASSERT_GT(Covered(reference), reference.size() / 4 / 2);  // the view is mostly covered
    EXPECT_EQ(Tiled(k, 2), reference);
    EXPECT_EQ(Layered(k, 2), reference);
}

TEST(TiledRasterizer, OrthographicSumsEqualTheDefinition) {
    const Case k = MakeCase(true, 131, 257, 6.5);
    const Sums reference = ReferenceSums(k.buffer, MakeSplatConstants(k.buffer, k.frame), k.layers);
    ASSERT_GT(Covered(reference), reference.size() / 4 / 2);
    EXPECT_EQ(Tiled(k, 3), reference);
    EXPECT_EQ(Layered(k, 3), reference);
}

// The widest image the CLI allows, with the cloud spread over its whole width and past
// both edges: square corners near x = 32768 must still fit the records.
TEST(TiledRasterizer, WidestImageSumsEqualTheDefinition) {
    Case k;
    PointCloud cloud = RandomCloud(20000, 9);
    for (std::size_t i = 0; i < cloud.Size(); ++i) cloud.x[i] *= 1.01f, cloud.y[i] *= 0.0008f;
    std::vector<std::uint16_t> multiplicity(cloud.Size());
    Rng rng(4);
    for (auto& m : multiplicity) m = std::uint16_t(rng.Below(5));
    k.buffer = BuildSplatBuffer(cloud, multiplicity, 4, 5);
    camera::Camera& cam = k.frame.camera;
    cam.eye = {0, 0, 10}, cam.lookAt = {0, 0, 0}, cam.up = {0, 1, 0};
    cam.orthographic = true, cam.width = 32768, cam.height = 24;
    cam.orthoHeight = 2.0 * 24 / 32768;  // x = -1..1 spans the width
    k.frame.crossSection = DefaultCrossSection(cam, 40.0);
    for (int j = 0; j < k.buffer.repeat; ++j) {
        Layer& layer = k.layers.emplace_back();
        layer.subset = j;
        k.buffer.ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) { layer.ranges.push_back({b, e}); });
    }
    const Sums reference = ReferenceSums(k.buffer, MakeSplatConstants(k.buffer, k.frame), k.layers);
    std::size_t rightEdge = 0;  // covered pixels in the last column
    for (int y = 0; y < 24; ++y) rightEdge += reference[(std::size_t(y) * 32768 + 32767) * 4 + 3] > 0;
    ASSERT_GT(rightEdge, 0u);
    EXPECT_EQ(Tiled(k, 2), reference);
    EXPECT_EQ(Layered(k, 2), reference);
}

TEST(TiledRasterizer, ManyBatchesAndAnyThreadCountGiveTheSameSums) {
    const Case k = MakeCase(false, 150, 97, 2.0);
    const Sums one = Tiled(k, 1);
    EXPECT_EQ(Tiled(k, 3), one);
    EXPECT_EQ(Tiled(k, 2, 5000), one);  // ~19 batches of layers
    EXPECT_EQ(Tiled(k, 2, 1), one);     // one layer per batch
    EXPECT_EQ(Layered(k, 1), one);
    EXPECT_EQ(Layered(k, 3), one);
    EXPECT_EQ(Layered(k, 64), one);     // more threads than layers
}

// The layer rasterizer keeps its frames between calls: a second call (other layers, then
// a smaller image) must start from clear frames, and with a per-pixel background both
// rasterizers sum the same K.
TEST(LayerRasterizer, FramesKeptBetweenCallsStartClearAndWeightsMatchTheTiledOnes) {
    Case k = MakeCase(false, 150, 97, 2.0);
    auto photo = std::make_shared<ImageRGB>(150, 97);
    k.frame.backgroundImage = photo;
    const SplatConstants c = MakeSplatConstants(k.buffer, k.frame);
    ASSERT_TRUE(c.perPixelBackground);
    const auto draw = [&](auto& rasterizer, std::span<const Layer> layers, TiledSums& sums) {
        RasterStats stats;
        rasterizer.Draw(k.buffer, c, layers, 2, sums, stats);
        return stats.pixelWrites;
    };
    TiledSums tiled, layered;
    tiled.Reset(c.width, c.height, true), layered.Reset(c.width, c.height, true);
    TiledRasterizer tiler;
    LayerRasterizer layerer;
    const std::span<const Layer> all(k.layers);
    // Layers in two calls into the same sums, as progressive rendering does.
    const std::size_t tiledWrites = draw(tiler, all, tiled);
    const std::size_t layeredWrites = draw(layerer, all.first(4), layered) + draw(layerer, all.subspan(4), layered);
    EXPECT_EQ(layeredWrites, tiledWrites);
    std::size_t weighted = 0;
    for (int t = 0; t < tiled.TileCount(); ++t) {
        ASSERT_EQ(tiled.TileOrNull(t) == nullptr, layered.TileOrNull(t) == nullptr) << t;
        if (!tiled.TileOrNull(t)) continue;
        for (int v = 0; v < TiledSums::kTilePixels; ++v) {
            ASSERT_EQ(tiled.WeightsOrNull(t)[v], layered.WeightsOrNull(t)[v]) << t << " " << v;
            weighted += tiled.WeightsOrNull(t)[v] > 0;
        }
    }
    EXPECT_GT(weighted, 150u * 97u / 2);
    EXPECT_EQ(TiledSumsRowMajor(layered), TiledSumsRowMajor(tiled));
    // Then a smaller image without a photo: the same as a new rasterizer's.
    Case small = MakeCase(true, 70, 50, 3.0);
    const Sums fresh = Layered(small, 2);
    const SplatConstants cs = MakeSplatConstants(small.buffer, small.frame);
    TiledSums again;
    again.Reset(cs.width, cs.height);
    RasterStats stats;
    layerer.Draw(small.buffer, cs, small.layers, 2, again, stats);
    EXPECT_EQ(TiledSumsRowMajor(again), fresh);
    EXPECT_GT(layerer.MemoryBytes(), std::size_t(70 * 50 * 36));
}

// OpenMP may give fewer threads than asked (here: a nested region, which gets one); the
// work must still be split by the threads there are, not by the number requested.
TEST(TiledRasterizer, FewerThreadsThanAskedStillDrawEverything) {
    const Case k = MakeCase(false, 150, 97, 2.0);
    const Sums full = Tiled(k, 1);
    Sums nested, nestedLayers;
    int team = 0;
#pragma omp parallel num_threads(2)
    {
#pragma omp single
        {
            team = omp_get_num_threads();
            nested = Tiled(k, 3);
            nestedLayers = Layered(k, 3);
        }
    }
    EXPECT_EQ(nested, full) << "outer team " << team;
    EXPECT_EQ(nestedLayers, full);
    // The buffer too: built inside a parallel region, it must equal the one built outside.
    PointCloud cloud = RandomCloud(5000, 2);
    const SplatBuffer outside = BuildSplatBuffer(cloud, {}, 7, 3);
    SplatBuffer inside;
#pragma omp parallel num_threads(2)
    {
#pragma omp single
        inside = BuildSplatBuffer(cloud, {}, 7, 3);
    }
    ASSERT_EQ(inside.splats.size(), outside.splats.size());
    for (std::size_t i = 0; i < outside.splats.size(); ++i) {
        ASSERT_EQ(inside.splats[i].x, outside.splats[i].x) << i;
        ASSERT_EQ(inside.splats[i].rgba, outside.splats[i].rgba) << i;
    }
}

TEST(TiledRasterizer, CountsEveryPassedDepthTest) {
    // One layer, every point at its own depth, 1-pixel splats on distinct pixels: each
    // point passes its depth test once.
    PointCloud cloud;
    for (int i = 0; i < 100; ++i) {
        cloud.x.push_back(float(i % 10) - 4.5f), cloud.y.push_back(float(i / 10) - 4.5f), cloud.z.push_back(0.f);
        cloud.rgba.push_back(0xFFFFFFFFu);
    }
    const SplatBuffer buffer = BuildSplatBuffer(cloud, {}, 1, 1);
    FrameSettings frame;
    frame.camera.eye = {0, 0, 10}, frame.camera.lookAt = {0, 0, 0}, frame.camera.up = {0, 1, 0};
    frame.camera.orthographic = true, frame.camera.orthoHeight = 10, frame.camera.width = frame.camera.height = 100;
    frame.crossSection = DefaultCrossSection(frame.camera, 1.0);
    RenderStats stats;
    const ImageRGB image = RenderOpaque(buffer, frame, &stats);
    EXPECT_EQ(stats.draws, 100u);
    EXPECT_EQ(stats.pixelWrites, 100u);
    int lit = 0;
    for (float v : image.rgb) lit += v > 0.5f;
    EXPECT_EQ(lit, 300);  // 100 white pixels x 3 channels
}

}  // namespace
}  // namespace lucent::render_cpu
