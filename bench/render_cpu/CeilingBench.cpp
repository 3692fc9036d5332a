// The real CPU pass (StochasticRenderer, L_R = 100) beside its ceiling (CeilingPass.h)
// on the same buffer, same draws, in the same process: per draw, and the ratio.
//
// Clouds: the generated building with normals (lucent generate building --normals), at
// LUCENT_BENCH_POINTS="1000000,10000000" (default) points, or the PLY/LAS files given as
// arguments. Each is prepared as `lucent render` prepares it, at natural density and at
// the default opacity 0.25; the size is LUCENT_BENCH_SIZE (default 1920x1080). Runs
// alternate real (automatic, then each rasterizer forced), ceiling, 5 times (LUCENT_BENCH_REPS); medians are printed.
// LUCENT_BENCH_DENSITY=natural or opacity measures only that one, LUCENT_BENCH_RASTERIZER=tiled
// or layers only that rasterizer (for profiling). Threads:
// OMP_NUM_THREADS (default all).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <omp.h>

#include "BenchSizes.h"
#include "CeilingPass.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/scene/SceneGenerator.h"

namespace {

using namespace lucent;

double Median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Process CPU seconds of f (both threads): on a machine shared with other work, wall
// time counts the time other processes held the cores, CPU time does not.
double CpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Timing {
    std::vector<double> wall, cpu;
    template <class F>
    void Add(F&& f) {
        const auto start = std::chrono::steady_clock::now();
        const double cpu0 = CpuSeconds();
        f();
        cpu.push_back(CpuSeconds() - cpu0);
        wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    bool Empty() const { return wall.empty(); }
};

int EnvInt(const char* name, int fallback) {
    const char* v = std::getenv(name);
    return v ? std::atoi(v) : fallback;
}

void Measure(const std::string& label, const PointCloud& cloud, bool naturalDensity, int width, int height, int reps) {
    pipelines::RenderRequest request;
    request.width = width, request.height = height;
    if (naturalDensity) request.opacity.reset();
    request.threads = omp_get_max_threads();
    auto preparedCloud = pipelines::PrepareCloud(cloud, request);
    if (!preparedCloud) {
        fmt::print(stderr, "{}: {}\n", label, preparedCloud.error());
        std::exit(1);
    }
    auto prepared = pipelines::PrepareRender(*preparedCloud, request);
    if (!prepared) {
        fmt::print(stderr, "{}: {}\n", label, prepared.error());
        std::exit(1);
    }
    // The renderer as `lucent render` runs it (the rasterizer it picks), and each
    // rasterizer forced, so the choice's threshold can be read from the same run.
    render_cpu::StochasticRenderer automatic(prepared->buffer), tiled(prepared->buffer), layers(prepared->buffer);
    tiled.UseRasterizer(render_cpu::RasterizerChoice::Tiled);
    layers.UseRasterizer(render_cpu::RasterizerChoice::Layers);
    bench::CeilingPass ceiling;
    Timing real, realTiled, realLayers, bare;
    std::uint64_t checksum = 0;
    const char* only = std::getenv("LUCENT_BENCH_RASTERIZER");  // for profiling one: tiled or layers
    const auto wanted = [&](const char* name) { return !only || !std::strcmp(only, name); };
    for (int r = 0; r < reps; ++r) {
        if (!only) real.Add([&] { checksum += automatic.Render(prepared->frame).rgb.size(); });
        if (wanted("tiled")) realTiled.Add([&] { checksum += tiled.Render(prepared->frame).rgb.size(); });
        if (wanted("layers")) realLayers.Add([&] { checksum += layers.Render(prepared->frame).rgb.size(); });
        bare.Add([&] { checksum += ceiling.Run(prepared->buffer, prepared->frame, request.threads); });
    }
    if (real.Empty()) real = realTiled.Empty() ? realLayers : realTiled;
    const double draws = double(ceiling.Draws());
    const double realS = Median(real.wall), bareS = Median(bare.wall);
    const double realCpu = Median(real.cpu), bareCpu = Median(bare.cpu);
    fmt::print("{:<44} {:>11.0f} draws  real {:8.1f} ms ({:7.1f} CPU ms) {:6.2f} ns/draw  ceiling {:7.1f} ms ({:7.1f} CPU ms) "
               "{:6.2f} ns/draw  ratio {:5.2f}, by CPU {:5.2f}  (by CPU: tiled {:5.2f}, layers {:5.2f}; checksum {})\n",
               fmt::format("{} {} {}x{}", label, naturalDensity ? "natural" : "opacity 0.25", width, height), draws,
               1e3 * realS, 1e3 * realCpu, 1e9 * realS / draws, 1e3 * bareS, 1e3 * bareCpu, 1e9 * bareS / draws, realS / bareS,
               realCpu / bareCpu, Median(realTiled.cpu) / bareCpu, Median(realLayers.cpu) / bareCpu, checksum % 1000);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    int width = 1920, height = 1080;
    if (const char* size = std::getenv("LUCENT_BENCH_SIZE")) std::sscanf(size, "%dx%d", &width, &height);
    const int reps = std::max(1, EnvInt("LUCENT_BENCH_REPS", 5));
    fmt::print("threads {}, L_R = 100, medians of {}\n", omp_get_max_threads(), reps);
    const std::string density = std::getenv("LUCENT_BENCH_DENSITY") ? std::getenv("LUCENT_BENCH_DENSITY") : "";
    const auto run = [&](const std::string& label, const PointCloud& cloud) {
        if (density != "opacity") Measure(label, cloud, true, width, height, reps);
        if (density != "natural") Measure(label, cloud, false, width, height, reps);
    };
    if (argc > 1) {
        for (int a = 1; a < argc; ++a) {
            auto cloud = io::ReadPointCloud(argv[a]);
            if (!cloud) {
                fmt::print(stderr, "{}\n", cloud.error());
                return 1;
            }
            run(argv[a], *cloud);
        }
        return 0;
    }
    for (const std::int64_t n : bench::PointCounts()) {
        scene::SceneOptions options;
        options.points = std::size_t(n);
        options.normals = true;
        auto cloud = scene::GenerateScene(options);
        if (!cloud) {
            fmt::print(stderr, "{}\n", cloud.error());
            return 1;
        }
        run(fmt::format("building {}M", double(n) / 1e6), *cloud);
    }
    return 0;
}
