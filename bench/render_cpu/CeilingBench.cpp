// The real CPU pass (StochasticRenderer, L_R = 100) beside its ceiling (CeilingPass.h)
// on the same buffer, same draws, in the same process: per draw, and the ratio.
//
// Clouds: the generated building with normals (lucent generate building --normals), at
// LUCENT_BENCH_POINTS="1000000,10000000" (default) points, or the PLY/LAS files given as
// arguments. Each is prepared as `lucent render` prepares it, at natural density and at
// the default opacity 0.25; the size is LUCENT_BENCH_SIZE (default 1920x1080). Runs
// alternate real, ceiling, 5 times (LUCENT_BENCH_REPS); medians are printed. Threads:
// OMP_NUM_THREADS (default all).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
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
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

template <class F>
double Seconds(F&& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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
    render_cpu::StochasticRenderer renderer(prepared->buffer);
    bench::CeilingPass ceiling;
    std::vector<double> real, bare;
    std::uint64_t checksum = 0;
    for (int r = 0; r < reps; ++r) {
        real.push_back(Seconds([&] { checksum += renderer.Render(prepared->frame).rgb.size(); }));
        bare.push_back(Seconds([&] { checksum += ceiling.Run(prepared->buffer, prepared->frame, request.threads); }));
    }
    const double draws = double(ceiling.Draws());
    const double realS = Median(real), bareS = Median(bare);
    fmt::print("{:<44} {:>11.0f} draws  real {:8.1f} ms {:6.2f} ns/draw  ceiling {:7.1f} ms {:6.2f} ns/draw  "
               "ratio {:5.2f}  (checksum {})\n",
               fmt::format("{} {} {}x{}", label, naturalDensity ? "natural" : "opacity 0.25", width, height), draws,
               1e3 * realS, 1e9 * realS / draws, 1e3 * bareS, 1e9 * bareS / draws, realS / bareS, checksum % 1000);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    int width = 1920, height = 1080;
    if (const char* size = std::getenv("LUCENT_BENCH_SIZE")) std::sscanf(size, "%dx%d", &width, &height);
    const int reps = std::max(1, EnvInt("LUCENT_BENCH_REPS", 5));
    fmt::print("threads {}, L_R = 100, medians of {}\n", omp_get_max_threads(), reps);
    const auto run = [&](const std::string& label, const PointCloud& cloud) {
        Measure(label, cloud, true, width, height, reps);
        Measure(label, cloud, false, width, height, reps);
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
