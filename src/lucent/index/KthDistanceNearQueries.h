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
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Cancel.h"
#include "lucent/core/PointCloud.h"

namespace lucent::index {

// The filter MedianKthDistanceNearQueries keeps points by: a point is kept when it lies
// in one of the 3 x 3 x 3 blocks of cells of side `cell` around a query, or in a cell
// sharing a bit of a 2 MiB table with one of those (about 2% more points at 10,000
// queries, which never changes a distance found within a block); one lookup per point.
// Passes over a cloud in blocks collect with it the points the whole cloud's call keeps.
class NearQueriesFilter {
public:
    NearQueriesFilter(std::span<const Eigen::Vector3f> queries, double cell);
    // False when the cell size does not settle it (no queries, or more than 2^20 cells
    // across them on an axis): the median is then not found this way.
    bool Valid() const { return valid_; }
    bool Keeps(float x, float y, float z) const {
        if (!valid_) return false;
        const std::uint64_t key = KeyOf(x, y, z);
        if (key == kEmpty) return false;
        const std::size_t b = Bit(key);
        return (bits_[b >> 6] >> (b & 63)) & 1;
    }

private:
    static constexpr int kAxisBits = 21;
    static constexpr int kFilterBits = 24;
    static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
    static std::size_t Bit(std::uint64_t key) { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> (64 - kFilterBits)); }
    double CellOf(float v) const { return std::floor(double(v) * inv_); }
    std::uint64_t KeyOf(float x, float y, float z) const;  // packed cell coordinates, or kEmpty outside the queries' range
    void Insert(std::uint64_t key) {
        const std::size_t b = Bit(key);
        bits_[b >> 6] |= std::uint64_t(1) << (b & 63);
    }
    std::vector<std::uint64_t> bits_;
    double inv_ = 0;
    double base_[3] = {}, limit_[3] = {};
    bool valid_ = false;
};

// Median over `queries` (indices of finite points) of the distance to the k-th nearest
// other finite point, in float as NeighbourGrid::KnnQuery computes it; blocks of cells of
// side `cell` (about the expected distance). nullopt where that cell size does not
// settle it (far too small, or more than 2^20 cells across the queries on an axis), and
// once `cancel` is seen (polled between its passes and per 64 queries).
std::optional<double> MedianKthDistanceNearQueries(const PointCloud& cloud, std::span<const std::uint32_t> queries,
                                                   int k, double cell, int threads, const CancelToken* cancel = nullptr);

}  // namespace lucent::index
