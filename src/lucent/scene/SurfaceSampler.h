#pragma once
// Turns a list of surfaces into a point cloud "sampled like a scan": exactly N points,
// density either uniform per area or falling off with distance from virtual scanner
// stations, Gaussian noise along the normal, colour from each surface's material.
#include <functional>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/scene/Surface.h"

namespace lucent::scene {

// Name of the uint8 attribute column holding each point's Part.
inline constexpr const char* kPartAttribute = "part";

// Density per unit area at p is proportional to
//   floorWeight + sum over stations k of min(1, (fullDensityRadiusM / |p - station_k|)^2),
// i.e. a terrestrial scanner's 1/d^2 fall-off, flat within fullDensityRadiusM (where the
// real angular step stops mattering) and never quite zero. No stations: uniform density.
// Occlusion is not modelled: every station "sees" every surface.
struct ScanDensity {
    std::vector<Eigen::Vector3d> stationsM;
    double fullDensityRadiusM = 2.0;
    double floorWeight = 0.05;
};

struct SceneDescription {
    std::string name;  // for progress and error messages
    std::vector<Surface> surfaces;
    ScanDensity density;
    double colourJitter = 0.0;  // each point's brightness scaled by 1 +- this (uniform)
};

struct SampleOptions {
    std::size_t points = 0;
    double noiseSigmaM = 0.0;  // standard deviation of the offset along the normal
    std::uint64_t seed = 1;
    bool normals = false;      // fill nx, ny, nz with the exact surface normals
    int threads = 0;           // 0: OpenMP's default
};

// Points are generated in fixed chunks of kChunkPoints, chunk c from its own generator
// seeded with (seed, c): the output depends on the seed only, never on the thread count.
inline constexpr std::size_t kChunkPoints = std::size_t(1) << 16;

// Fills x, y, z, rgba, the "part" attribute and (if asked) nx, ny, nz straight into the
// cloud's columns: 17 bytes/point, 29 with normals, nothing else per point. Runs on
// `threads` threads; `progress` is called from one thread only.
// Fails for 0 points, negative or non-finite noise, an empty or degenerate surface list.
Result<PointCloud> SampleSurfaces(const SceneDescription& scene, const SampleOptions& options,
                                  const ProgressFn& progress = {});

// The same points in blocks of 2M (32 chunks), in order, never all in memory: visit
// gets each block (the columns above, valid during the call). Concatenated, the blocks
// are SampleSurfaces' cloud.
Result<void> SampleSurfacesInBlocks(const SceneDescription& scene, const SampleOptions& options,
                                    const std::function<Result<void>(const PointCloud& block)>& visit,
                                    const ProgressFn& progress = {});

}  // namespace lucent::scene
