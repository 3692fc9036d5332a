#include "lucent/index/KthDistanceNearQueries.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <omp.h>

#include "lucent/index/NeighbourGrid.h"

namespace lucent::index {

NearQueriesFilter::NearQueriesFilter(std::span<const Eigen::Vector3f> queries, double cell)
    : bits_(std::size_t(1) << (kFilterBits - 6), 0) {
    if (queries.empty() || !(cell > 0) || !std::isfinite(cell)) return;
    // Cells relative to the lowest query cell less one, so every cell of a block is >= 0.
    inv_ = 1.0 / cell;
    for (int a = 0; a < 3; ++a) base_[a] = std::numeric_limits<double>::infinity();
    double top[3] = {-base_[0], -base_[0], -base_[0]};
    for (const Eigen::Vector3f& p : queries)
        for (int a = 0; a < 3; ++a) base_[a] = std::min(base_[a], CellOf(p[a]) - 1), top[a] = std::max(top[a], CellOf(p[a]) + 1);
    for (int a = 0; a < 3; ++a)
        if (!(top[a] - base_[a] < double(1 << (kAxisBits - 1)))) return;
    for (int a = 0; a < 3; ++a) limit_[a] = top[a] - base_[a];
    valid_ = true;
    for (const Eigen::Vector3f& p : queries) {
        const std::uint64_t centre = KeyOf(p.x(), p.y(), p.z());
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    Insert(centre + std::uint64_t(std::int64_t(dx) + (std::int64_t(dy) << kAxisBits) + (std::int64_t(dz) << (2 * kAxisBits))));
    }
}

std::uint64_t NearQueriesFilter::KeyOf(float x, float y, float z) const {
    const double c[3] = {CellOf(x) - base_[0], CellOf(y) - base_[1], CellOf(z) - base_[2]};
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
        if (!(c[a] >= 0 && c[a] <= limit_[a])) return kEmpty;  // also NaN
        key |= std::uint64_t(c[a]) << (a * kAxisBits);
    }
    return key;
}

std::optional<double> MedianKthDistanceNearQueries(const PointCloud& cloud, std::span<const std::uint32_t> queries,
                                                   int k, double cell, int threads, const CancelToken* cancel) {
    if (queries.empty() || !(cell > 0) || !std::isfinite(cell)) return std::nullopt;
    const double inv = 1.0 / cell;
    const auto cellOf = [&](float v) { return std::floor(double(v) * inv); };
    std::vector<Eigen::Vector3f> queryPoints;
    queryPoints.reserve(queries.size());
    for (const std::uint32_t q : queries) queryPoints.push_back(cloud.Local(q));
    const NearQueriesFilter blocks(queryPoints, cell);
    if (!blocks.Valid()) return std::nullopt;

    // The points in the blocks, slice by slice (polling `cancel` every 64k points: at
    // 100M points this pass takes seconds).
    constexpr std::size_t kPointsPerPoll = std::size_t(1) << 16;
    const std::size_t n = cloud.Size();
    std::vector<PointCloud> kept(std::size_t(std::max(threads, 1)));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (std::size_t t = 0; t < kept.size(); ++t) {
        PointCloud& mine = kept[t];
        const std::size_t begin = n * t / kept.size(), end = n * (t + 1) / kept.size();
        for (std::size_t i = begin; i < end; ++i) {
            if ((i - begin) % kPointsPerPoll == 0 && IsCancelled(cancel)) break;
            if (blocks.Keeps(cloud.x[i], cloud.y[i], cloud.z[i]))
                mine.x.push_back(cloud.x[i]), mine.y.push_back(cloud.y[i]), mine.z.push_back(cloud.z[i]);
        }
    }
    if (IsCancelled(cancel)) return std::nullopt;
    PointCloud near;
    near.origin = cloud.origin;
    std::size_t total = 0;
    for (const PointCloud& part : kept) total += part.Size();
    near.x.reserve(total), near.y.reserve(total), near.z.reserve(total);
    for (PointCloud& part : kept) {
        near.x.insert(near.x.end(), part.x.begin(), part.x.end());
        near.y.insert(near.y.end(), part.y.begin(), part.y.end());
        near.z.insert(near.z.end(), part.z.begin(), part.z.end());
        part = PointCloud();
    }
    auto grid = NeighbourGrid::Build(near, cell, threads, {}, cancel);  // fails at once when cancelled
    if (!grid || IsCancelled(cancel)) return std::nullopt;

    // Per query its distance, exact where the k-th neighbour lies within its block's reach
    // (less a margin for rounding); else +inf, with the reach as a lower bound.
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> distance(queries.size());
    std::vector<double> lowerBound(queries.size(), std::numeric_limits<double>::infinity());
    bool skipped = false;
#pragma omp parallel num_threads(threads) reduction(|| : skipped)
    {
        std::vector<Neighbour> found;
#pragma omp for schedule(dynamic, 64)
        for (std::size_t j = 0; j < queries.size(); ++j) {
            if (!skipped && j % 64 == 0) skipped = IsCancelled(cancel);
            if (skipped) continue;
            const std::uint32_t q = queries[j];
            const float p[3] = {cloud.x[q], cloud.y[q], cloud.z[q]};
            double reach = std::numeric_limits<double>::infinity();
            for (int a = 0; a < 3; ++a) {
                const double c = cellOf(p[a]);
                reach = std::min({reach, double(p[a]) - (c - 1) * cell, (c + 2) * cell - double(p[a])});
            }
            reach *= 1 - 1e-4;
            grid->KnnQuery(cloud.Local(q), k + 1, found);  // + 1: the point itself comes first
            const float d = found.size() == std::size_t(k) + 1 ? std::sqrt(found.back().distanceSquared) : inf;
            if (double(d) < reach) distance[j] = d;
            else distance[j] = inf, lowerBound[j] = reach;
        }
    }
    if (skipped) return std::nullopt;
    const auto middle = distance.begin() + std::ptrdiff_t((distance.size() - 1) / 2);
    std::nth_element(distance.begin(), middle, distance.end());
    const double median = double(*middle);
    // Every unsettled query lies at or above the median: its rank among the others holds.
    if (!(median <= *std::min_element(lowerBound.begin(), lowerBound.end()))) return std::nullopt;
    return median;
}

}  // namespace lucent::index
