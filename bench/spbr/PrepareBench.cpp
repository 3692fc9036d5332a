// The preparation of a render in memory, step by step, on the generated building (the
// scene `lucent generate building` writes): the default radius, the density grid, the
// whole density estimate, the multiplicities and the splat buffer. What bench/run.sh
// prepare reports beside the whole-process figure (lucent_prepare_stages_bench); points
// per second via SetItemsProcessed; threads = OpenMP's default.
#include <cmath>
#include <numeric>

#include <benchmark/benchmark.h>

#include "BenchSizes.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/scene/SceneGenerator.h"
#include "lucent/spbr/OpacityControl.h"
#include "lucent/spbr/SplatBuffer.h"

namespace lucent::bench {
namespace {

constexpr int kRepeat = 100;  // L_R

struct Prepared {
    PointCloud cloud;
    double areaRadius = 0;
    LargeVector<float> area;
    LargeVector<std::uint16_t> multiplicity;
};

const Prepared& PreparedOf(std::size_t points) {
    static std::size_t cachedPoints = 0;
    static Prepared cached;
    if (cachedPoints == points) return cached;
    cached = {};
    scene::SceneOptions options;
    options.points = points, options.normals = true;
    cached.cloud = std::move(*scene::GenerateScene(options));
    const double r20 = index::DefaultRadius(cached.cloud);
    cached.areaRadius = spbr::AreaRadius(r20, double(ComputeBounds(cached.cloud).Extent().maxCoeff()));
    cached.area = spbr::EstimateAreaPerPoint(cached.cloud);
    // A cross-section that draws a typical point about 1.37 times at opacity 0.25, as
    // the 100M render at 1920x1080 does (136,953,281 draws).
    std::vector<float> sorted(cached.area.begin(), cached.area.end());
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    const double medianArea = sorted[sorted.size() / 2];
    const double s = -kRepeat * std::log(1 - 0.25) * medianArea / 1.37;
    spbr::OpacityOptions opacity;
    opacity.opacity = 0.25, opacity.crossSection = s, opacity.repeat = kRepeat;
    cached.multiplicity = spbr::MultiplicitiesForOpacity(cached.area, opacity)->perPoint;
    cachedPoints = points;
    return cached;
}

void BM_DefaultRadius(benchmark::State& state) {
    const Prepared& p = PreparedOf(std::size_t(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(index::DefaultRadius(p.cloud));
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_DensityGrid(benchmark::State& state) {
    const Prepared& p = PreparedOf(std::size_t(state.range(0)));
    for (auto _ : state) {
        auto grid = index::NeighbourGrid::Build(p.cloud, p.areaRadius);
        benchmark::DoNotOptimize(grid->CellCount());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_AreaPerPoint(benchmark::State& state) {
    const Prepared& p = PreparedOf(std::size_t(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(spbr::EstimateAreaPerPoint(p.cloud).data());
    state.SetItemsProcessed(state.iterations() * state.range(0));
    // How the estimate splits: cells, and those sparse enough for the 16-nearest fallback.
    auto grid = index::NeighbourGrid::Build(p.cloud, p.areaRadius);
    std::size_t fallbacks = 0;
    std::vector<index::Neighbour> found;
    for (std::size_t c = 0; c < grid->CellCount(); ++c)
        fallbacks += spbr::EstimateCellArea(*grid, p.cloud, c, p.areaRadius, found).nearest != 0;
    state.counters["cells"] = double(grid->CellCount());
    state.counters["fallbacks"] = double(fallbacks);
}

// The count stage alone: every cell's estimate on a grid built once (process CPU time:
// both threads count).
void BM_DensityCount(benchmark::State& state) {
    const Prepared& p = PreparedOf(std::size_t(state.range(0)));
    auto grid = index::NeighbourGrid::Build(p.cloud, p.areaRadius);
    LargeVector<float> cellArea(grid->CellCount());
    for (auto _ : state) {
        spbr::EstimateCellAreas(*grid, p.cloud, p.areaRadius, cellArea);
        benchmark::DoNotOptimize(cellArea.data());
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(grid->CellCount()));
}

void BM_SplatBuffer(benchmark::State& state) {
    const Prepared& p = PreparedOf(std::size_t(state.range(0)));
    std::size_t draws = 0;
    for (auto _ : state) {
        const spbr::SplatBuffer buffer = spbr::BuildSplatBuffer(p.cloud, p.multiplicity, kRepeat, 1);
        draws = buffer.splats.size();
    }
    state.counters["stored"] = double(draws);
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void Register() {
    for (const std::int64_t n : PointCounts("10000000")) {
        for (auto* b : {benchmark::RegisterBenchmark("DefaultRadius", BM_DefaultRadius),
                        benchmark::RegisterBenchmark("DensityGrid", BM_DensityGrid),
                        benchmark::RegisterBenchmark("AreaPerPoint", BM_AreaPerPoint),
                        benchmark::RegisterBenchmark("DensityCount", BM_DensityCount),
                        benchmark::RegisterBenchmark("SplatBuffer", BM_SplatBuffer)})
            b->Arg(n)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
    }
}

}  // namespace
}  // namespace lucent::bench

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    lucent::bench::Register();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
}
