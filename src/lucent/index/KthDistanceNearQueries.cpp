#include "lucent/index/KthDistanceNearQueries.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <omp.h>

#include "lucent/index/NeighbourGrid.h"

namespace lucent::index {
namespace {

constexpr int kAxisBits = 21;
constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

// The cells of the blocks as bits of a 2 MiB table indexed by a hash of the cell: a
// point is kept when its cell's bit is set. Other cells sharing a bit only add points
// (about 2% more at the 270,000 cells of 10,000 queries), which never changes a distance
// found within a block; one table lookup per point, in cache, is the whole filter.
class CellBits {
public:
    static constexpr int kBits = 24;
    CellBits() : words_(std::size_t(1) << (kBits - 6), 0) {}
    void Insert(std::uint64_t key) {
        const std::size_t b = Bit(key);
        words_[b >> 6] |= std::uint64_t(1) << (b & 63);
    }
    bool Contains(std::uint64_t key) const {
        const std::size_t b = Bit(key);
        return (words_[b >> 6] >> (b & 63)) & 1;
    }

private:
    static std::size_t Bit(std::uint64_t key) { return std::size_t((key * 0x9E3779B97F4A7C15ull) >> (64 - kBits)); }
    std::vector<std::uint64_t> words_;
};

}  // namespace

std::optional<double> MedianKthDistanceNearQueries(const PointCloud& cloud, std::span<const std::uint32_t> queries,
                                                   int k, double cell, int threads) {
    if (queries.empty() || !(cell > 0) || !std::isfinite(cell)) return std::nullopt;
    // Cells relative to the lowest query cell less one, so every cell of a block is >= 0.
    const double inv = 1.0 / cell;
    const auto cellOf = [&](float v) { return std::floor(double(v) * inv); };
    double base[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::infinity()};
    double top[3] = {-base[0], -base[0], -base[0]};
    for (const std::uint32_t q : queries) {
        const float p[3] = {cloud.x[q], cloud.y[q], cloud.z[q]};
        for (int a = 0; a < 3; ++a) base[a] = std::min(base[a], cellOf(p[a]) - 1), top[a] = std::max(top[a], cellOf(p[a]) + 1);
    }
    for (int a = 0; a < 3; ++a)
        if (!(top[a] - base[a] < double(1 << (kAxisBits - 1)))) return std::nullopt;
    const double limit[3] = {top[0] - base[0], top[1] - base[1], top[2] - base[2]};
    // Packed coordinates of a point's cell, or kEmpty outside the queries' range.
    const auto keyOf = [&](float x, float y, float z) {
        const double c[3] = {cellOf(x) - base[0], cellOf(y) - base[1], cellOf(z) - base[2]};
        std::uint64_t key = 0;
        for (int a = 0; a < 3; ++a) {
            if (!(c[a] >= 0 && c[a] <= limit[a])) return kEmpty;  // also NaN
            key |= std::uint64_t(c[a]) << (a * kAxisBits);
        }
        return key;
    };
    CellBits blocks;
    for (const std::uint32_t q : queries) {
        const std::uint64_t centre = keyOf(cloud.x[q], cloud.y[q], cloud.z[q]);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    blocks.Insert(centre + std::uint64_t(std::int64_t(dx) + (std::int64_t(dy) << kAxisBits) +
                                                         (std::int64_t(dz) << (2 * kAxisBits))));
    }

    // The points in the blocks, slice by slice.
    const std::size_t n = cloud.Size();
    std::vector<PointCloud> kept(std::size_t(std::max(threads, 1)));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (std::size_t t = 0; t < kept.size(); ++t) {
        PointCloud& mine = kept[t];
        const std::size_t begin = n * t / kept.size(), end = n * (t + 1) / kept.size();
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint64_t key = keyOf(cloud.x[i], cloud.y[i], cloud.z[i]);
            if (key != kEmpty && blocks.Contains(key))
                mine.x.push_back(cloud.x[i]), mine.y.push_back(cloud.y[i]), mine.z.push_back(cloud.z[i]);
        }
    }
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
    auto grid = NeighbourGrid::Build(near, cell, threads);
    if (!grid) return std::nullopt;

    // Per query its distance, exact where the k-th neighbour lies within its block's reach
    // (less a margin for rounding); else +inf, with the reach as a lower bound.
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> distance(queries.size());
    std::vector<double> lowerBound(queries.size(), std::numeric_limits<double>::infinity());
#pragma omp parallel num_threads(threads)
    {
        std::vector<Neighbour> found;
#pragma omp for schedule(dynamic, 64)
        for (std::size_t j = 0; j < queries.size(); ++j) {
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
    const auto middle = distance.begin() + std::ptrdiff_t((distance.size() - 1) / 2);
    std::nth_element(distance.begin(), middle, distance.end());
    const double median = double(*middle);
    // Every unsettled query lies at or above the median: its rank among the others holds.
    if (!(median <= *std::min_element(lowerBound.begin(), lowerBound.end()))) return std::nullopt;
    return median;
}

}  // namespace lucent::index
