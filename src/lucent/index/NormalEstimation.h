#pragma once
// Step 1 of SPBR: a normal per point by PCA over its neighbourhood (by default a ball
// of radius R, as in the paper). The normal is the eigenvector of the smallest
// eigenvalue of the neighbourhood's covariance; its sign is left open (the renderer
// flips it per view).
//
// Results depend only on the cloud and the options, never on the thread count: each
// point's neighbourhood is read in grid order and reduced in a fixed order.
//
// The pass is local: a point's normal depends only on points within R of it (within
// its K nearest in knn mode). A cloud larger than memory can therefore be processed tile
// by tile, each tile loaded with a halo of R around it (a halo of the K-th neighbour
// distance in knn mode), keeping the normals of the tile's own points.
//
// Memory: the cloud's normal columns (12 bytes/point), the curvature column when asked
// (4), and the NeighbourGrid (about 12 bytes/point on scans; 24 more during its sort,
// before the normal columns are allocated), and 16 MiB of results in the grid's order.
// With an x, y, z cloud (12) the peak is about 36 bytes/point either way: 36.6 measured
// (peak RSS) at 10^8 points.
// Stable API: EstimateNormals, NormalOptions, NormalSummary, DropNonFinitePoints.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lucent/core/Cancel.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/index/NeighbourGrid.h"

namespace lucent::index {

inline constexpr std::uint64_t kDefaultNormalSeed = 0x5eed'0001;
// The default radius is the median, over a seeded sample of kDefaultRadiusSamples
// points, of the distance to the kDefaultRadiusNeighbour-th nearest other point.
inline constexpr int kDefaultRadiusNeighbour = 20;
inline constexpr std::size_t kDefaultRadiusSamples = 10000;

// The normal pass keeps its results in the grid's order for rounds of cells holding up
// to this many points (16 bytes each), then stores them in the cloud's order.
inline constexpr std::size_t kNormalRoundPoints = std::size_t(1) << 20;

struct NormalOptions {
    double radius = 0;            // ball radius in the cloud's units; 0 with knn == 0: DefaultRadius
    int knn = 0;                  // > 0: the knn nearest points instead of a ball (radius must be 0)
    int maxNeighbours = 0;        // ball mode: keep only the M nearest of the ball; 0 = all
    bool curvature = false;       // also fill attribute "curvature" (float32)
    int threads = 0;              // 0: OpenMP's default
    std::uint64_t seed = kDefaultNormalSeed;  // picks the DefaultRadius sample
    // Polled between stages, between the passes of the grid build and once per chunk of
    // 64 grid cells of the normal pass; null: cannot be cancelled. The DefaultRadius
    // sample (10^4 queries) and a pass of the grid build run to their end.
    const CancelToken* cancel = nullptr;
    // For a part of a cloud (a tile with its halo) to get the whole cloud's normals: the
    // whole cloud's grid cell size (NormalSummary::cellSize; 0: chosen here) and its
    // frame (the whole cloud's bounds; null: this cloud's). See NeighbourGrid::Build.
    double cellSize = 0;
    const Bounds* gridFrame = nullptr;
    // Only the points [pointsBegin, pointsEnd) (cloud indices) get normals; the others stay
    // zero. Each is the normal the whole pass gives it (its neighbourhood is read from the
    // whole cloud), so ranges computed apart (MPI ranks) assemble into the same columns.
    // pointsEnd 0: to the last point.
    std::size_t pointsBegin = 0, pointsEnd = 0;
};

struct NormalSummary {
    std::size_t points = 0;        // normals written (the cloud's size)
    std::size_t zeroNormals = 0;   // fewer than 3 neighbours, all coincident, or non-finite point
    std::size_t nonFinite = 0;     // points with NaN/Inf coordinates: not indexed, zero normal
    double radius = 0;             // ball radius used (0 in knn mode)
    bool defaultRadius = false;    // radius was chosen by DefaultRadius
    int knn = 0;                   // neighbour count used in knn mode
    double meanNeighbours = 0;     // average neighbourhood size, the point itself included
    std::uint64_t neighbours = 0;  // the sum of the neighbourhood sizes (of the range's finite points)
    std::size_t rangePoints = 0;   // finite points of the range (all finite points without one)
    double cellSize = 0;           // of the grid used
    std::size_t gridBytes = 0;     // memory held by the grid during the pass
};

// Fills cloud.nx, ny, nz (unit, or zero where undefined), and attribute "curvature" =
// lambda0 / (lambda0 + lambda1 + lambda2) when options.curvature (0 where the normal
// is zero). A point's neighbourhood includes the point itself. Fails on invalid options,
// a cloud the grid cannot index (see NeighbourGrid::Build), or with "cancelled" when
// options.cancel was cancelled before the pass finished: the normal and curvature
// columns are then partly written (or not at all) and not to be used.
// progress is called from the calling thread only.
// `lucent normals` calls DropNonFinitePoints first; do the same to get identical normals
// (the default radius samples by point index, so removed points shift the sample).
Result<NormalSummary> EstimateNormals(PointCloud& cloud, const NormalOptions& options = {},
                                      const ProgressFn& progress = {});

// The radius EstimateNormals uses when none is given. 0 for fewer than two finite points
// or when all sampled neighbours coincide. Deterministic for a given cloud and seed.
// `cancel` is checked between its stages (its grid builds included); once seen it
// returns early with an unspecified value: callers check the token.
double DefaultRadius(const PointCloud& cloud, std::uint64_t seed = kDefaultNormalSeed, int threads = 0,
                     const CancelToken* cancel = nullptr);
// The same on an existing grid over `cloud` (any cell size gives the same answer).
double DefaultRadius(const NeighbourGrid& grid, const PointCloud& cloud, std::uint64_t seed = kDefaultNormalSeed);

// DefaultRadius's steps for a cloud of finite points seen in blocks (out of core), with
// the answer of the whole: the subsample its cell size is guessed from (every
// NeighbourDistanceStride-th point; a block's share, firstId its first point's index),
// the guess from the whole subsample, and the ids of the sample whose median k-th
// distance is the radius (index::MedianKthDistanceNearQueries with cell = 2 x guess).
std::size_t NeighbourDistanceStride(std::size_t finitePoints);
PointCloud NeighbourDistanceSubsample(const PointCloud& cloud, std::size_t finitePoints, std::uint64_t firstId = 0);
double GuessNeighbourDistanceFromSubsample(const PointCloud& sub, std::size_t finitePoints, int k, int threads);
std::vector<std::uint64_t> DefaultRadiusSampleIds(std::uint64_t finitePoints, std::uint64_t seed = kDefaultNormalSeed);

// Removes points with a NaN or infinite coordinate (every column follows), keeping the
// order of the rest; returns how many were removed. `rangeEnds` (ascending, e.g. where
// each input of several ends) are moved down by the points removed before them.
std::size_t DropNonFinitePoints(PointCloud& cloud, std::span<std::size_t> rangeEnds = {});

}  // namespace lucent::index
