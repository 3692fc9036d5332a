#pragma once
// The sample of a cloud's surface that the orientation analysis reads: about 100,000
// points with a normal (plenty for directions, and 1,000 points for a plane of 1% of the
// surface), each weighted by the surface area it stands for.
//
// Which points: point `id` (its global id) is in the sample when HashIndex(seed, id) falls
// below a threshold set by the cloud's point count alone, so parts of a cloud held by
// different processes each pick their own members of the one sample.
//
// Weights: scans are densest near the scanner, so a point count would make the floor
// around the scanner outweigh a whole facade. Each occupied voxel of the sample weighs 1,
// shared by its points: a cheap proxy for area, from counts per voxel that parts of a
// cloud can sum. The voxel side is chosen from the sample's bounds so that an occupied
// voxel holds about 8 samples.
//
// Memory: 28 bytes per sampled point (3 MB at most), plus up to 28 during the voxel count.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/PointCloud.h"

namespace lucent::analysis {

inline constexpr std::uint64_t kSurfaceSampleSeed = 0x0417'5eed;
inline constexpr std::uint64_t kMaxSurfaceSamples = 100'000;

// Whether point `id` of a cloud of `pointCount` points is in the sample (all of them
// when pointCount <= kMaxSurfaceSamples).
bool InSurfaceSample(std::uint64_t id, std::uint64_t pointCount);

struct SurfaceSample {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // positions are offsets from it
    std::vector<Eigen::Vector3f> position;
    std::vector<Eigen::Vector3f> normal;               // unit, sign as stored
    std::vector<float> weight;                         // area proxy; sums to the occupied voxel count
    double totalWeight = 0;
    double voxelSize = 0;

    std::size_t Size() const { return position.size(); }
};

// The sample of `cloud`, whose point i has global id firstId + i in a cloud of
// `pointCount` points (0: the cloud is the whole). Points without a normal (zero or
// non-finite) or with non-finite coordinates are left out. Needs normals: empty without.
SurfaceSample SampleSurface(const PointCloud& cloud, std::uint64_t firstId = 0, std::uint64_t pointCount = 0);
// SampleSurface in two steps, for a cloud seen in blocks: each block's members (no
// weights), appended in id order, then the weights of the whole sample.
SurfaceSample CollectSurfaceSample(const PointCloud& cloud, std::uint64_t firstId = 0, std::uint64_t pointCount = 0);
void WeighSurfaceSample(SurfaceSample& sample);

}  // namespace lucent::analysis
