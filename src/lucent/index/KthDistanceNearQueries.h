#pragma once
// The median k-th neighbour distance of a few query points of a large cloud (the default
// radius's statistic) without indexing the whole cloud: one pass keeps the points that
// lie in the 3 x 3 x 3 blocks of cells around the queries, and only those are indexed.
// The answer is the one a grid of every point gives, exactly: a query whose k-th
// distance among the kept points stays inside its block has its exact distance; one whose
// does not has a distance of at least its block's reach, and the median is only returned
// when those queries all lie above it.
#include <cstdint>
#include <optional>
#include <span>

#include "lucent/core/PointCloud.h"

namespace lucent::index {

// Median over `queries` (indices of finite points) of the distance to the k-th nearest
// other finite point, in float as NeighbourGrid::KnnQuery computes it; blocks of cells of
// side `cell` (about the expected distance). nullopt where that cell size does not
// settle it (far too small, or more than 2^20 cells across the queries on an axis).
std::optional<double> MedianKthDistanceNearQueries(const PointCloud& cloud, std::span<const std::uint32_t> queries,
                                                   int k, double cell, int threads);

}  // namespace lucent::index
