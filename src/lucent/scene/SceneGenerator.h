#pragma once
// Synthetic test scenes, in metres with +Z up (the LAS convention):
//   cube      the paper's Fig. 3: a 1 m cube centred on the origin, [-0.5, 0.5]^3, with an
//             internal horizontal plate at z = 0, a vertical wall at x = 0 below it and a
//             small box standing on it; uniform density, no noise by default.
//   building  a two-storey house on the footprint [0, 20] x [0, 12], ridge at z = 8.5:
//             floors, slabs, outer walls with windows and doors, partitions making rooms,
//             a gable roof with overhangs and a stone staircase; density falls off with
//             distance from scanner stations in every room and around the house, and
//             5 mm of noise by default.
//   plane     [-5, 5]^2 at z = 0, normal +Z, one colour, uniform density, no noise.
// Every cloud carries a uint8 "part" column (Part in Surface.h) naming each point's structure.
#include <optional>
#include <string_view>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/scene/SurfaceSampler.h"

namespace lucent::scene {

enum class SceneKind { Cube, Building, Plane };

// "cube", "building" or "plane"; anything else is an error that lists the names.
Result<SceneKind> ParseSceneKind(std::string_view name);
std::string_view Name(SceneKind kind);

std::size_t DefaultPointCount(SceneKind kind);  // cube 500,000; building 2,000,000; plane 1,000,000
double DefaultNoiseSigmaM(SceneKind kind);      // building 0.005 m, cube and plane 0

struct SceneOptions {
    SceneKind kind = SceneKind::Building;
    std::optional<std::size_t> points;       // unset: DefaultPointCount
    std::optional<double> noiseSigmaM;       // unset: DefaultNoiseSigmaM
    std::uint64_t seed = 1;
    bool normals = false;
    int threads = 0;                         // 0: all
};

// The surfaces, scanner stations and colour jitter of each scene (one file each).
SceneDescription DescribeCube();
SceneDescription DescribeBuilding();
SceneDescription DescribePlane();
SceneDescription Describe(SceneKind kind);

// Describe(kind) sampled with the options; see SampleSurfaces for memory and threading.
Result<PointCloud> GenerateScene(const SceneOptions& options, const ProgressFn& progress = {});
// The same cloud in blocks (SampleSurfacesInBlocks), for writing more than fits in memory.
Result<void> GenerateSceneInBlocks(const SceneOptions& options, const std::function<Result<void>(const PointCloud&)>& visit,
                                   const ProgressFn& progress = {});
// The points GenerateScene makes for these options.
std::size_t PointCount(const SceneOptions& options);

}  // namespace lucent::scene
