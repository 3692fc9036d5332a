// Generation throughput: points per second for each scene, with and without normals.
#include <benchmark/benchmark.h>

#include "lucent/scene/SceneGenerator.h"

namespace lucent::scene {
namespace {

void GenerateBench(benchmark::State& state, SceneKind kind, bool normals) {
    SceneOptions options;
    options.kind = kind;
    options.points = std::size_t(state.range(0));
    options.normals = normals;
    for (auto _ : state) {
        auto cloud = GenerateScene(options);
        benchmark::DoNotOptimize(cloud);
    }
    state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_GenerateBuilding(benchmark::State& s) { GenerateBench(s, SceneKind::Building, false); }
void BM_GenerateBuildingWithNormals(benchmark::State& s) { GenerateBench(s, SceneKind::Building, true); }
void BM_GenerateCube(benchmark::State& s) { GenerateBench(s, SceneKind::Cube, false); }
void BM_GeneratePlane(benchmark::State& s) { GenerateBench(s, SceneKind::Plane, false); }

BENCHMARK(BM_GenerateBuilding)->Arg(1'000'000)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GenerateBuildingWithNormals)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GenerateCube)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GeneratePlane)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace lucent::scene

BENCHMARK_MAIN();
