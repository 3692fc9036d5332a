// SPBR with L_R subsets against one plain z-buffered pass over the same points, with
// the same shading and splat sizes, at 1920x1080. The ratio is the figure that matters:
// the target is SPBR(L_R = 100) <= 2x the opaque pass.
//
// Sizes: LUCENT_BENCH_POINTS="1000000,10000000" (default). Threads: OMP_NUM_THREADS.
#include <cstdlib>
#include <map>
#include <sstream>

#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include "BenchSizes.h"

#include "lucent/camera/Camera.h"
#include "lucent/core/Random.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/render_cpu/StochasticRenderer.h"

namespace lucent::render_cpu {

using spbr::FrameSettings;
using spbr::SplatBuffer;
using spbr::BuildSplatBuffer;
using spbr::DefaultCrossSection;
namespace {

// A building-sized box (20 x 12 x 8 m) with floors and partition walls: points on
// axis-aligned rectangles, area-weighted, with exact normals and per-wall colours.
PointCloud BoxBuilding(std::size_t n) {
    struct Rect { Eigen::Vector3f corner, u, v; std::uint32_t rgb; };
    const std::vector<Rect> rects = {
        {{0, 0, 0}, {20, 0, 0}, {0, 12, 0}, PackRgb(170, 120, 80)},   // ground floor
        {{0, 0, 4}, {20, 0, 0}, {0, 12, 0}, PackRgb(160, 110, 70)},   // upper floor
        {{0, 0, 8}, {20, 0, 0}, {0, 12, 0}, PackRgb(150, 60, 50)},    // roof
        {{0, 0, 0}, {20, 0, 0}, {0, 0, 8}, PackRgb(220, 215, 200)},   // south wall
        {{0, 12, 0}, {20, 0, 0}, {0, 0, 8}, PackRgb(220, 215, 200)},  // north wall
        {{0, 0, 0}, {0, 12, 0}, {0, 0, 8}, PackRgb(210, 205, 190)},   // west wall
        {{20, 0, 0}, {0, 12, 0}, {0, 0, 8}, PackRgb(210, 205, 190)},  // east wall
        {{7, 0, 0}, {0, 12, 0}, {0, 0, 8}, PackRgb(200, 200, 210)},   // partitions
        {{13, 0, 0}, {0, 12, 0}, {0, 0, 8}, PackRgb(200, 200, 210)},
        {{0, 6, 0}, {20, 0, 0}, {0, 0, 8}, PackRgb(190, 210, 200)},
    };
    std::vector<double> cumulative;
    double total = 0;
    for (const auto& r : rects) cumulative.push_back(total += r.u.cross(r.v).norm());
    PointCloud c;
    c.Resize(0);
    c.x.resize(n), c.y.resize(n), c.z.resize(n), c.rgba.resize(n), c.nx.resize(n), c.ny.resize(n), c.nz.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        const double pick = UnitFloat(HashIndex(9, i, 0)) * total;
        std::size_t k = 0;
        while (k + 1 < rects.size() && cumulative[k] < pick) ++k;
        const Rect& r = rects[k];
        const Eigen::Vector3f p = r.corner + UnitFloat(HashIndex(9, i, 1)) * r.u + UnitFloat(HashIndex(9, i, 2)) * r.v;
        const Eigen::Vector3f nrm = r.u.cross(r.v).normalized();
        c.x[i] = p.x(), c.y[i] = p.y(), c.z[i] = p.z();
        c.rgba[i] = r.rgb;
        c.nx[i] = nrm.x(), c.ny[i] = nrm.y(), c.nz[i] = nrm.z();
    }
    return c;
}

FrameSettings Frame() {
    FrameSettings f;
    f.camera = camera::FrameBounds({0, 0, 0}, {20, 12, 8}, {0, 0, 1}, 45, false, 1920, 1080);
    f.crossSection = DefaultCrossSection(f.camera, 1.0);
    f.shading.lightWorld = Eigen::Vector3f(0.3f, -0.4f, 0.85f).normalized();
    return f;
}

struct Fixture {
    PointCloud cloud;
    SplatBuffer spbr, single;
};

Fixture& Get(std::size_t n) {
    static std::map<std::size_t, Fixture> cache;
    auto it = cache.find(n);
    if (it == cache.end()) {
        it = cache.emplace(n, Fixture{}).first;
        it->second.cloud = BoxBuilding(n);
        it->second.spbr = BuildSplatBuffer(it->second.cloud, {}, 100, 1);
        it->second.single = BuildSplatBuffer(it->second.cloud, {}, 1, 1);
    }
    return it->second;
}

void BM_SpbrRepeat100(benchmark::State& state) {
    const Fixture& fx = Get(std::size_t(state.range(0)));
    StochasticRenderer renderer(fx.spbr);
    const FrameSettings f = Frame();
    for (auto _ : state) benchmark::DoNotOptimize(renderer.Render(f).rgb.data());
    state.SetItemsProcessed(std::int64_t(state.iterations()) * state.range(0));
}

void BM_OpaquePass(benchmark::State& state) {
    const Fixture& fx = Get(std::size_t(state.range(0)));
    const FrameSettings f = Frame();
    for (auto _ : state) benchmark::DoNotOptimize(RenderOpaque(fx.single, f).rgb.data());
    state.SetItemsProcessed(std::int64_t(state.iterations()) * state.range(0));
}

void BM_BuildSplatBuffer(benchmark::State& state) {
    const Fixture& fx = Get(std::size_t(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(BuildSplatBuffer(fx.cloud, {}, 100, 1).splats.data());
    state.SetItemsProcessed(std::int64_t(state.iterations()) * state.range(0));
}

const bool kRegistered = [] {
    for (auto n : lucent::bench::PointCounts()) {
        benchmark::RegisterBenchmark("BM_OpaquePass", BM_OpaquePass)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("BM_SpbrRepeat100", BM_SpbrRepeat100)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("BM_BuildSplatBuffer", BM_BuildSplatBuffer)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
    }
    return true;
}();

}  // namespace
}  // namespace lucent::render_cpu

BENCHMARK_MAIN();
