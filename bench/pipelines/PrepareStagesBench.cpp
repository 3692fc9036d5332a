// File to image, stage by stage: read, PrepareCloud, PrepareRender (its stages as its
// progress reports name them: density estimate, ordering points, ...), the CPU pass,
// with wall and process CPU seconds per stage (CPU seconds stay meaningful on a loaded
// machine, where other processes take the cores) and the peak resident memory.
//
// Usage: lucent_prepare_stages_bench FILE [--natural-density] [--size WxH]; threads:
// OMP_NUM_THREADS (default all). Each run is one process: run it several times for medians.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/render_cpu/StochasticRenderer.h"

namespace {

double CpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double WallSeconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Prints one line per stage: the time from its start to the start of the next.
class StageClock {
public:
    void Start(const std::string& stage) {
        Stop();
        stage_ = stage, wall_ = WallSeconds(), cpu_ = CpuSeconds();
    }
    void Stop() {
        if (stage_.empty()) return;
        const double wall = WallSeconds() - wall_, cpu = CpuSeconds() - cpu_;
        fmt::print("  {:<34} {:8.2f} s wall {:8.2f} s CPU\n", stage_, wall, cpu);
        totalWall_ += wall, totalCpu_ += cpu;
        stage_.clear();
    }
    void Total() {
        Stop();
        fmt::print("  {:<34} {:8.2f} s wall {:8.2f} s CPU\n", "total", totalWall_, totalCpu_);
    }

private:
    std::string stage_;
    double wall_ = 0, cpu_ = 0, totalWall_ = 0, totalCpu_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
    using namespace lucent;
    if (argc < 2) {
        fmt::print(stderr, "usage: {} FILE [--natural-density] [--size WxH]\n", argv[0]);
        return 2;
    }
    pipelines::RenderRequest request;
    request.width = 1920, request.height = 1080;
    for (int a = 2; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--natural-density")) request.opacity.reset();
        else if (!std::strcmp(argv[a], "--size") && a + 1 < argc) std::sscanf(argv[++a], "%dx%d", &request.width, &request.height);
    }
    fmt::print("{} ({}), {}x{}, L_R = {}, threads {}\n", argv[1], request.opacity ? "opacity 0.25" : "natural density",
               request.width, request.height, request.repeat, omp_get_max_threads());
    StageClock clock;
    clock.Start("read");
    auto cloud = io::ReadPointCloud(argv[1]);
    if (!cloud) {
        fmt::print(stderr, "{}\n", cloud.error());
        return 1;
    }
    const std::size_t points = cloud->Size();
    pipelines::JobControl job;
    std::string last;
    job.progress = [&](std::string_view stage, double) {
        if (stage != last) last = std::string(stage), clock.Start("  " + last);
    };
    clock.Start("prepare cloud");
    auto prepared = pipelines::PrepareCloud(std::move(*cloud), request, job);
    if (!prepared) {
        fmt::print(stderr, "{}\n", prepared.error());
        return 1;
    }
    clock.Start("prepare render");
    last.clear();
    auto render = pipelines::PrepareRender(*prepared, request, job);
    if (!render) {
        fmt::print(stderr, "{}\n", render.error());
        return 1;
    }
    clock.Start("CPU pass");
    render_cpu::StochasticRenderer renderer(render->buffer);
    const ImageRGB image = renderer.Render(render->frame);
    clock.Total();
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    fmt::print("  {} points, {} draws, peak {:.0f} MiB ({:.1f} B/point); image checksum {:.6g}\n", points,
               render->report.draws, double(usage.ru_maxrss) / 1024, double(usage.ru_maxrss) * 1024 / double(points),
               double(image.rgb[image.rgb.size() / 2]));
    return 0;
}
