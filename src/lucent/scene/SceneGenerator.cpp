#include "lucent/scene/SceneGenerator.h"

#include <string>

namespace lucent::scene {

Result<SceneKind> ParseSceneKind(std::string_view name) {
    for (SceneKind kind : {SceneKind::Cube, SceneKind::Building, SceneKind::Plane})
        if (name == Name(kind)) return kind;
    return Fail("unknown scene '" + std::string(name) + "' (expected cube, building or plane)");
}

std::string_view Name(SceneKind kind) {
    switch (kind) {
        case SceneKind::Cube: return "cube";
        case SceneKind::Building: return "building";
        case SceneKind::Plane: return "plane";
    }
    return "?";
}

std::size_t DefaultPointCount(SceneKind kind) {
    switch (kind) {
        case SceneKind::Cube: return 500'000;
        case SceneKind::Building: return 2'000'000;
        case SceneKind::Plane: return 1'000'000;
    }
    return 0;
}

double DefaultNoiseSigmaM(SceneKind kind) { return kind == SceneKind::Building ? 0.005 : 0.0; }

SceneDescription Describe(SceneKind kind) {
    switch (kind) {
        case SceneKind::Cube: return DescribeCube();
        case SceneKind::Building: return DescribeBuilding();
        case SceneKind::Plane: return DescribePlane();
    }
    return {};
}

namespace {

SampleOptions SampleOptionsOf(const SceneOptions& options) {
    SampleOptions sample;
    sample.points = PointCount(options);
    sample.noiseSigmaM = options.noiseSigmaM.value_or(DefaultNoiseSigmaM(options.kind));
    sample.seed = options.seed;
    sample.normals = options.normals;
    sample.threads = options.threads;
    return sample;
}

}  // namespace

std::size_t PointCount(const SceneOptions& options) { return options.points.value_or(DefaultPointCount(options.kind)); }

Result<PointCloud> GenerateScene(const SceneOptions& options, const ProgressFn& progress) {
    return SampleSurfaces(Describe(options.kind), SampleOptionsOf(options), progress);
}

Result<void> GenerateSceneInBlocks(const SceneOptions& options, const std::function<Result<void>(const PointCloud&)>& visit,
                                   const ProgressFn& progress) {
    return SampleSurfacesInBlocks(Describe(options.kind), SampleOptionsOf(options), visit, progress);
}

}  // namespace lucent::scene
