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

Result<PointCloud> GenerateScene(const SceneOptions& options, const ProgressFn& progress) {
    SampleOptions sample;
    sample.points = options.points.value_or(DefaultPointCount(options.kind));
    sample.noiseSigmaM = options.noiseSigmaM.value_or(DefaultNoiseSigmaM(options.kind));
    sample.seed = options.seed;
    sample.normals = options.normals;
    sample.threads = options.threads;
    return SampleSurfaces(Describe(options.kind), sample, progress);
}

}  // namespace lucent::scene
