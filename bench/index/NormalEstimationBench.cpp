// The normal pass on the scanned-building-like cloud, in memory (no file I/O): grid
// build, each neighbourhood mode, and the 3x3 solver alone. Points per second via
// SetItemsProcessed; threads = OpenMP's default.
#include <benchmark/benchmark.h>

#include "ScanScene.h"
#include "lucent/core/Random.h"
#include "lucent/index/NeighbourGrid.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/index/SymmetricEigen.h"

namespace lucent::bench {
namespace {

const ScanScene& SceneOf(std::size_t points) {
    static std::size_t cachedPoints = 0;
    static ScanScene cached;
    if (cachedPoints != points) cached = MakeScanScene(points), cachedPoints = points;
    return cached;
}

void BM_NeighbourGridBuild(benchmark::State& state) {
    const ScanScene& scene = SceneOf(std::size_t(state.range(0)));
    for (auto _ : state) {
        auto grid = index::NeighbourGrid::Build(scene.cloud, scene.radius);
        benchmark::DoNotOptimize(grid->CellCount());
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

// The default radius from the points around its sample (what DefaultRadius does) beside
// the same answer from a grid of every point (what it did).
void BM_DefaultRadius(benchmark::State& state) {
    const ScanScene& scene = SceneOf(std::size_t(state.range(0)));
    for (auto _ : state) benchmark::DoNotOptimize(index::DefaultRadius(scene.cloud));
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_DefaultRadiusFullGrid(benchmark::State& state) {
    const ScanScene& scene = SceneOf(std::size_t(state.range(0)));
    for (auto _ : state) {
        auto grid = index::NeighbourGrid::Build(scene.cloud, scene.radius);
        benchmark::DoNotOptimize(index::DefaultRadius(*grid, scene.cloud));
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void RunNormals(benchmark::State& state, index::NormalOptions options, bool giveRadius) {
    const ScanScene& scene = SceneOf(std::size_t(state.range(0)));
    if (giveRadius) options.radius = scene.radius;
    PointCloud cloud = scene.cloud;
    double neighbours = 0;
    for (auto _ : state) {
        auto summary = index::EstimateNormals(cloud, options);
        neighbours = summary->meanNeighbours;
    }
    state.counters["neighbours"] = neighbours;
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_EstimateNormalsRadius(benchmark::State& state) { RunNormals(state, {}, true); }
void BM_EstimateNormalsDefaultRadius(benchmark::State& state) { RunNormals(state, {}, false); }
void BM_EstimateNormalsRadiusMax30(benchmark::State& state) { RunNormals(state, {.maxNeighbours = 30}, true); }
void BM_EstimateNormalsKnn16(benchmark::State& state) { RunNormals(state, {.knn = 16}, false); }

void BM_SolveSymmetricEigen(benchmark::State& state) {
    Rng rng(1);
    std::vector<Eigen::Matrix3d> matrices(1024);
    for (auto& m : matrices) {
        Eigen::Matrix3d a;
        for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = rng.Gauss();
        m = a * Eigen::Vector3d(0.01, 1, 2).asDiagonal() * a.transpose();
    }
    std::size_t i = 0;
    for (auto _ : state) benchmark::DoNotOptimize(index::SolveSymmetricEigen(matrices[i++ & 1023]));
    state.SetItemsProcessed(state.iterations());
}

BENCHMARK(BM_NeighbourGridBuild)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DefaultRadius)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DefaultRadiusFullGrid)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EstimateNormalsRadius)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EstimateNormalsDefaultRadius)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EstimateNormalsRadiusMax30)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EstimateNormalsKnn16)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SolveSymmetricEigen);

}  // namespace
}  // namespace lucent::bench

BENCHMARK_MAIN();
