// The orientation pass (analysis/) next to the normal pass it reuses, on the
// scanned-building-like cloud with its normals estimated once: the sample, the normal
// clusters, and the whole analysis (sample, clusters, up, planes). The budget:
// the whole analysis within 10% of the normal pass. Threads = OpenMP's default.
#include <benchmark/benchmark.h>

#include "ScanScene.h"
#include "lucent/analysis/Orientations.h"
#include "lucent/index/NormalEstimation.h"

namespace lucent::bench {
namespace {

const PointCloud& CloudWithNormals(std::size_t points) {
    static std::size_t cachedPoints = 0;
    static PointCloud cached;
    if (cachedPoints != points) {
        cached = MakeScanScene(points).cloud;
        (void)index::EstimateNormals(cached);
        cachedPoints = points;
    }
    return cached;
}

void BM_NormalPass(benchmark::State& state) {
    PointCloud cloud = CloudWithNormals(std::size_t(state.range(0)));
    for (auto _ : state) {
        cloud.nx.clear(), cloud.ny.clear(), cloud.nz.clear();
        benchmark::DoNotOptimize(index::EstimateNormals(cloud));
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_SampleSurface(benchmark::State& state) {
    const PointCloud& cloud = CloudWithNormals(std::size_t(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(analysis::SampleSurface(cloud));
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_ClusterNormals(benchmark::State& state) {
    const analysis::SurfaceSample sample = analysis::SampleSurface(CloudWithNormals(std::size_t(state.range(0))));
    for (auto _ : state) benchmark::DoNotOptimize(analysis::ClusterNormals(sample));
}

void BM_Orientations(benchmark::State& state) {
    const PointCloud& cloud = CloudWithNormals(std::size_t(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(analysis::AnalyseOrientations(analysis::SampleSurface(cloud)));
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

}  // namespace

BENCHMARK(BM_NormalPass)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SampleSurface)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ClusterNormals)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Orientations)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace lucent::bench

BENCHMARK_MAIN();
