// The viewer's two back ends on the generated building, at the viewer's window size:
//   BM_GpuConverged        all L_R = 100 subsets (a converged frame), GlRenderer
//   BM_GpuSubsets/k        one frame while moving: k subsets (+ the resolve draw)
//   BM_CpuConverged        the same on StochasticRenderer (+ Resolve, as the CPU back end shows it)
//   BM_CpuSubsets/k
// Items are point draws, so items/s reads as points per second. Headless EGL context:
// llvmpipe on a machine without a GPU (then GALLIUM_DRIVER / LP_NUM_THREADS apply).
//
// Sizes: LUCENT_BENCH_POINTS="1000000,10000000" (default); LUCENT_BENCH_SIZE="1280x720".
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>

#include <benchmark/benchmark.h>

#include "BenchSizes.h"
#include <epoxy/gl.h>

#include "lucent/camera/Camera.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/render_gpu/GlRenderer.h"
#include "lucent/render_gpu/HeadlessContext.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::render_gpu {
namespace {

constexpr int kRepeat = 100;

std::pair<int, int> WindowSize() {
    int w = 1280, h = 720;
    if (const char* env = std::getenv("LUCENT_BENCH_SIZE")) std::sscanf(env, "%dx%d", &w, &h);
    return {w, h};
}

struct Fixture {
    spbr::SplatBuffer buffer;
    spbr::FrameSettings frame;
    std::unique_ptr<GlRenderer> gpu;
};

HeadlessContext* Context() {
    static auto context = HeadlessContext::Create();
    return context ? context->get() : nullptr;
}

Fixture& Get(std::size_t n) {
    Context();  // first, so the context outlives the fixtures' GL objects at exit
    static std::map<std::size_t, Fixture> cache;
    auto it = cache.find(n);
    if (it != cache.end()) return it->second;
    Fixture& fx = cache[n];
    scene::SceneOptions options;
    options.kind = scene::SceneKind::Building;
    options.points = n;
    options.normals = true;
    auto generated = scene::GenerateScene(options);
    if (!generated) {
        std::fprintf(stderr, "%s\n", generated.error().c_str());
        std::abort();
    }
    PointCloud cloud = std::move(*generated);
    const Bounds b = ComputeBounds(cloud);
    const auto [w, h] = WindowSize();
    fx.frame.camera = camera::FrameBounds(cloud.origin + b.min.cast<double>(), cloud.origin + b.max.cast<double>(),
                                          {0, 0, 1}, 45, false, w, h);
    fx.frame.crossSection = spbr::DefaultCrossSection(fx.frame.camera, 1.0);
    fx.frame.shading.lightWorld = Eigen::Vector3f(0.3f, -0.4f, 0.85f).normalized();
    fx.buffer = spbr::BuildSplatBuffer(cloud, {}, kRepeat, 1);
    if (Context()) {
        auto gpu = GlRenderer::Create(fx.buffer);
        if (!gpu) {
            std::fprintf(stderr, "%s\n", gpu.error().c_str());
            std::abort();
        }
        fx.gpu = std::move(*gpu);
    }
    return fx;
}

void BM_GpuConverged(benchmark::State& state) {
    if (!Context()) return state.SkipWithError("no GL context");
    Fixture& fx = Get(std::size_t(state.range(0)));
    for (auto _ : state) {
        fx.gpu->Begin(fx.frame);
        fx.gpu->RenderSubsets(0, kRepeat);
        fx.gpu->Finish();
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(fx.buffer.DrawCount()));
    state.counters["GPU_MB"] = double(fx.gpu->PointBytes()) / 1e6;
}

// A window-sized RGBA8 target standing in for the window (a surfaceless context has none).
GLuint WindowStandIn(int w, int h) {
    static GLuint fbo = 0;
    if (fbo) return fbo;
    GLuint colour = 0;
    glGenRenderbuffers(1, &colour);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    return fbo;
}

void BM_GpuSubsets(benchmark::State& state) {
    if (!Context()) return state.SkipWithError("no GL context");
    Fixture& fx = Get(std::size_t(state.range(0)));
    const int k = int(state.range(1));
    const auto [w, h] = WindowSize();
    const GLuint window = WindowStandIn(w, h);
    for (auto _ : state) {
        fx.gpu->Begin(fx.frame);
        fx.gpu->RenderSubsets(0, k);
        glBindFramebuffer(GL_FRAMEBUFFER, window);
        fx.gpu->DrawResolved(0, 0, w, h);
        fx.gpu->Finish();
    }
    if (glGetError() != GL_NO_ERROR) state.SkipWithError("GL error while drawing");
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(fx.buffer.DrawCount()) * k / kRepeat);
}

void BM_CpuConverged(benchmark::State& state) {
    Fixture& fx = Get(std::size_t(state.range(0)));
    render_cpu::StochasticRenderer cpu(fx.buffer);
    for (auto _ : state) {
        cpu.Begin(fx.frame);
        cpu.RenderSubsets(0, kRepeat);
        benchmark::DoNotOptimize(cpu.Resolve().rgb.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(fx.buffer.DrawCount()));
}

void BM_CpuSubsets(benchmark::State& state) {
    Fixture& fx = Get(std::size_t(state.range(0)));
    const int k = int(state.range(1));
    render_cpu::StochasticRenderer cpu(fx.buffer);
    for (auto _ : state) {
        cpu.Begin(fx.frame);
        cpu.RenderSubsets(0, k);
        benchmark::DoNotOptimize(cpu.Resolve().rgb.data());
    }
    state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(fx.buffer.DrawCount()) * k / kRepeat);
}

const bool kRegistered = [] {
    for (auto n : lucent::bench::PointCounts()) {
        benchmark::RegisterBenchmark("BM_GpuConverged", BM_GpuConverged)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("BM_GpuSubsets", BM_GpuSubsets)->Args({n, 1})->Args({n, 5})->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("BM_CpuConverged", BM_CpuConverged)->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime();
        benchmark::RegisterBenchmark("BM_CpuSubsets", BM_CpuSubsets)->Args({n, 1})->Args({n, 5})->Unit(benchmark::kMillisecond)->UseRealTime();
    }
    return true;
}();

}  // namespace
}  // namespace lucent::render_gpu

BENCHMARK_MAIN();
