#include "lucent/index/NormalEstimation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/index/SymmetricEigen.h"

namespace lucent::index {
namespace {

std::uint64_t SplitMix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

bool IsFinitePoint(const PointCloud& cloud, std::size_t i) {
    return std::isfinite(cloud.x[i]) && std::isfinite(cloud.y[i]) && std::isfinite(cloud.z[i]);
}

int ThreadCount(int requested) { return requested > 0 ? requested : omp_get_max_threads(); }

// Median over `queries` of the distance to the k-th nearest other point.
double MedianKthDistance(const NeighbourGrid& grid, const PointCloud& cloud, std::span<const std::uint32_t> queries,
                         int k, int threads) {
    if (queries.empty() || grid.IndexedPoints() < 2) return 0;
    std::vector<float> distance(queries.size());
#pragma omp parallel num_threads(threads)
    {
        std::vector<Neighbour> found;
#pragma omp for schedule(dynamic, 64)
        for (std::size_t q = 0; q < queries.size(); ++q) {
            const std::uint32_t i = queries[q];
            grid.KnnQuery(cloud.Local(i), k + 1, found);  // + 1: the point itself comes first
            distance[q] = found.empty() ? 0.f : std::sqrt(found.back().distanceSquared);
        }
    }
    const auto middle = distance.begin() + std::ptrdiff_t((distance.size() - 1) / 2);
    std::nth_element(distance.begin(), middle, distance.end());
    return double(*middle);
}

// A cell size close to the k-th neighbour distance, cheaply: the k-th neighbour
// distance in a strided subsample of at most 100000 points, scaled as for a surface
// (distances shrink with the square root of density). Only speed depends on it.
double GuessNeighbourDistance(const PointCloud& cloud, std::size_t finitePoints, int k, int threads) {
    constexpr std::size_t kSubsample = 100000;
    const std::size_t n = cloud.Size();
    const std::size_t stride = std::max<std::size_t>(1, finitePoints / kSubsample);
    PointCloud sub;
    for (std::size_t i = 0; i < n; i += stride)
        if (IsFinitePoint(cloud, i)) sub.x.push_back(cloud.x[i]), sub.y.push_back(cloud.y[i]), sub.z.push_back(cloud.z[i]);
    const Bounds bounds = ComputeBounds(sub);
    const double diagonal = bounds.Empty() ? 0.0 : double(bounds.Extent().norm());
    if (!(diagonal > 0)) return 1.0;
    auto grid = NeighbourGrid::Build(sub, diagonal / std::sqrt(double(sub.Size())), threads);
    if (!grid) return diagonal / std::sqrt(double(finitePoints));
    std::vector<std::uint32_t> queries;
    const std::size_t queryStride = std::max<std::size_t>(1, sub.Size() / 256);
    for (std::size_t i = 0; i < sub.Size(); i += queryStride) queries.push_back(std::uint32_t(i));
    const double inSubsample = MedianKthDistance(*grid, sub, queries, k, threads);
    const double guess = inSubsample * std::sqrt(double(sub.Size()) / double(finitePoints));
    return guess > 0 ? guess : diagonal * 1e-3;
}

std::vector<std::uint32_t> DefaultRadiusSample(const PointCloud& cloud, std::size_t finitePoints, std::uint64_t seed) {
    std::vector<std::uint32_t> sample;
    const std::size_t n = cloud.Size();
    if (finitePoints <= kDefaultRadiusSamples) {
        for (std::size_t i = 0; i < n; ++i)
            if (IsFinitePoint(cloud, i)) sample.push_back(std::uint32_t(i));
        return sample;
    }
    std::uint64_t state = seed;
    sample.reserve(kDefaultRadiusSamples);
    while (sample.size() < kDefaultRadiusSamples) {
        const std::size_t i = std::size_t(SplitMix64(state) % n);
        if (IsFinitePoint(cloud, i)) sample.push_back(std::uint32_t(i));
    }
    return sample;
}

// Sums over a neighbourhood of offsets from the query point: the covariance is formed
// from these in double, and offsets from the query keep float cancellation small.
struct Moments {
    float n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
    void Add(float dx, float dy, float dz) {
        n += 1, sx += dx, sy += dy, sz += dz;
        sxx += dx * dx, sxy += dx * dy, sxz += dx * dz, syy += dy * dy, syz += dy * dz, szz += dz * dz;
    }
};

// The hot loop: every candidate within radiusSquared of q. Compiled for AVX-512 and
// AVX2 too, picked at load time (one machine always runs the same variant, so results
// stay deterministic).
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
Moments BallMoments(const float* px, const float* py, const float* pz, std::size_t count, float qx, float qy,
                    float qz, float radiusSquared) {
    float n = 0, sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
#pragma omp simd reduction(+ : n, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz)
    for (std::size_t j = 0; j < count; ++j) {
        const float dx = px[j] - qx, dy = py[j] - qy, dz = pz[j] - qz;
        const float w = dx * dx + dy * dy + dz * dz <= radiusSquared ? 1.f : 0.f;
        const float wx = w * dx, wy = w * dy, wz = w * dz;
        n += w, sx += wx, sy += wy, sz += wz;
        sxx += wx * dx, sxy += wx * dy, sxz += wx * dz, syy += wy * dy, syz += wy * dz, szz += wz * dz;
    }
    return {n, sx, sy, sz, sxx, sxy, sxz, syy, syz, szz};
}

// Quantised cell positions to floats relative to the query cell's corner.
void Decode(const std::uint16_t* __restrict q, std::size_t count, float scale, float offset, float* __restrict out) {
    for (std::size_t i = 0; i < count; ++i) out[i] = float(q[i]) * scale + offset;
}

struct PointNormal {
    Eigen::Vector3f normal = Eigen::Vector3f::Zero();
    float curvature = 0;
    bool zero = true;
};

PointNormal NormalFromMoments(const Moments& m) {
    PointNormal out;
    if (m.n < 3) return out;
    const double inv = 1.0 / double(m.n);
    const Eigen::Vector3d mean(m.sx * inv, m.sy * inv, m.sz * inv);
    Eigen::Matrix3d c;
    c(0, 0) = m.sxx * inv - mean.x() * mean.x();
    c(1, 0) = m.sxy * inv - mean.x() * mean.y();
    c(2, 0) = m.sxz * inv - mean.x() * mean.z();
    c(1, 1) = m.syy * inv - mean.y() * mean.y();
    c(2, 1) = m.syz * inv - mean.y() * mean.z();
    c(2, 2) = m.szz * inv - mean.z() * mean.z();
    c(0, 1) = c(1, 0), c(0, 2) = c(2, 0), c(1, 2) = c(2, 1);
    if (!(c.trace() > 0)) return out;  // all neighbours coincide
    const SymmetricEigen eigen = SolveSymmetricEigen(c);
    const double sum = eigen.values.sum();
    out.normal = eigen.smallestVector.cast<float>();
    out.curvature = sum > 0 ? float(eigen.values[0] / sum) : 0.f;
    out.zero = false;
    return out;
}

struct BlockCell {
    std::size_t cell;
    int dx, dy, dz;  // offset from the query cell
};

struct Scratch {
    std::vector<BlockCell> cells;                        // the block's occupied cells
    std::vector<float> px, py, pz;                       // candidates, relative to the cell's corner
    std::vector<std::pair<float, std::uint32_t>> ranked; // (distance^2, candidate) for capped / knn
    std::vector<Neighbour> exact;                        // knn fallback
};

struct PassTotals {
    std::size_t zeroNormals = 0;
    std::uint64_t neighbours = 0;
};

// One pass over the grid's cells. The candidates of a cell (points of the cells within
// `block` cells of it) are gathered once into contiguous float arrays, relative to the
// cell's corner, and shared by all its points.
PassTotals RunPass(const NeighbourGrid& grid, PointCloud& cloud, const NormalOptions& options, double radius,
                   float* curvature, int threads, const ProgressFn& progress) {
    const float h = float(grid.CellSize());
    const bool knnMode = options.knn > 0;
    const int block = knnMode ? 1 : std::max(1, int(std::ceil(radius / grid.CellSize() - 1e-9)));
    const float radiusF = float(radius), radiusSquared = radiusF * radiusF;
    const std::size_t cap = knnMode ? std::size_t(options.knn) : std::size_t(options.maxNeighbours);
    const CellCoord perAxis = grid.CellsPerAxis();
    const auto qx = grid.QuantX(), qy = grid.QuantY(), qz = grid.QuantZ();
    const float quantToLocal = h / NeighbourGrid::kQuantSteps;
    const std::size_t cellCount = grid.CellCount();
    std::atomic<std::size_t> cellsDone{0};
    const std::string_view stage = "estimating normals";
    std::size_t zeroNormals = 0;
    std::uint64_t neighbours = 0;

#pragma omp parallel num_threads(threads) reduction(+ : zeroNormals, neighbours)
    {
        Scratch scratch;
        const bool reporter = omp_get_thread_num() == 0;
        std::size_t cellsSinceReport = 0;
#pragma omp for schedule(dynamic, 64)
        for (std::size_t cell = 0; cell < cellCount; ++cell) {
            const CellCoord coord = grid.Coord(cell);
            // Find the block's cells first, so the candidate arrays are sized once.
            scratch.cells.clear();
            std::size_t capacity = 0, ownBegin = 0, ownEnd = 0;
            // Walk the block by stepping Morton codes (cheaper than encoding each cell).
            std::uint64_t keyZ = grid.CellKey(cell);
            for (int i = 0; i < block; ++i) keyZ = NeighbourGrid::MortonStep(keyZ, 2, -1);
            for (int dz = -block; dz <= block; ++dz, keyZ = NeighbourGrid::MortonStep(keyZ, 2, +1)) {
                std::uint64_t keyY = keyZ;
                for (int i = 0; i < block; ++i) keyY = NeighbourGrid::MortonStep(keyY, 1, -1);
                for (int dy = -block; dy <= block; ++dy, keyY = NeighbourGrid::MortonStep(keyY, 1, +1)) {
                    std::uint64_t key = keyY;
                    for (int i = 0; i < block; ++i) key = NeighbourGrid::MortonStep(key, 0, -1);
                    const bool rowInside = unsigned(coord.z + dz) < unsigned(perAxis.z) && unsigned(coord.y + dy) < unsigned(perAxis.y);
                    for (int dx = -block; dx <= block; ++dx, key = NeighbourGrid::MortonStep(key, 0, +1)) {
                        if (!rowInside || unsigned(coord.x + dx) >= unsigned(perAxis.x)) continue;
                        const std::int64_t other = grid.FindCellByKey(key);
                        if (other < 0) continue;
                        scratch.cells.push_back({std::size_t(other), dx, dy, dz});
                        capacity += grid.CellBegin(std::size_t(other) + 1) - grid.CellBegin(std::size_t(other));
                    }
                }
            }
            if (scratch.px.size() < capacity) scratch.px.resize(capacity), scratch.py.resize(capacity), scratch.pz.resize(capacity);
            float* px = scratch.px.data();
            float* py = scratch.py.data();
            float* pz = scratch.pz.data();
            std::size_t count = 0;
            for (const BlockCell& b : scratch.cells) {
                const float ox = float(b.dx) * h + 0.5f * quantToLocal, oy = float(b.dy) * h + 0.5f * quantToLocal,
                            oz = float(b.dz) * h + 0.5f * quantToLocal;
                const bool own = b.dx == 0 && b.dy == 0 && b.dz == 0;
                if (own) ownBegin = count;
                const std::uint32_t begin = grid.CellBegin(b.cell), end = grid.CellBegin(b.cell + 1);
                // All of the cell's points: a plain loop the compiler vectorises beats
                // filtering here, since BallMoments tests the distance anyway.
                Decode(qx.data() + begin, end - begin, quantToLocal, ox, px + count);
                Decode(qy.data() + begin, end - begin, quantToLocal, oy, py + count);
                Decode(qz.data() + begin, end - begin, quantToLocal, oz, pz + count);
                count += end - begin;
                if (own) ownEnd = count;
            }
            const std::uint32_t firstSorted = grid.CellBegin(cell);

            for (std::size_t own = ownBegin; own < ownEnd; ++own) {
                const float x0 = px[own], y0 = py[own], z0 = pz[own];
                const std::uint32_t original = grid.OriginalIndex(firstSorted + (own - ownBegin));
                Moments m;
                if (!knnMode) m = BallMoments(px, py, pz, count, x0, y0, z0, radiusSquared);
                if (knnMode || (cap > 0 && m.n > float(cap))) {
                    // Rank the candidates (ball members only, in ball mode) by distance; ties by
                    // position in grid order, so the chosen set is deterministic.
                    scratch.ranked.clear();
                    for (std::size_t j = 0; j < count; ++j) {
                        const float dx = px[j] - x0, dy = py[j] - y0, dz = pz[j] - z0;
                        const float d2 = dx * dx + dy * dy + dz * dz;
                        if (knnMode || d2 <= radiusSquared) scratch.ranked.emplace_back(d2, std::uint32_t(j));
                    }
                    bool complete = scratch.ranked.size() >= cap;
                    if (complete) {
                        std::nth_element(scratch.ranked.begin(), scratch.ranked.begin() + std::ptrdiff_t(cap - 1),
                                         scratch.ranked.end());
                        if (knnMode) {
                            // The block is complete within this distance of the point.
                            float covered = std::numeric_limits<float>::infinity();
                            const float local[3] = {x0, y0, z0};
                            const std::int32_t c[3] = {coord.x, coord.y, coord.z}, n[3] = {perAxis.x, perAxis.y, perAxis.z};
                            for (int a = 0; a < 3; ++a) {
                                if (c[a] - block > 0) covered = std::min(covered, local[a] + float(block) * h);
                                if (c[a] + block < n[a] - 1) covered = std::min(covered, float(block + 1) * h - local[a]);
                            }
                            complete = scratch.ranked[cap - 1].first <= covered * covered;
                        }
                    }
                    m = Moments{};
                    if (complete || !knnMode) {
                        const std::size_t keep = std::min(cap, scratch.ranked.size());
                        for (std::size_t r = 0; r < keep; ++r) {
                            const std::uint32_t j = scratch.ranked[r].second;
                            m.Add(px[j] - x0, py[j] - y0, pz[j] - z0);
                        }
                    } else {  // sparse region: an exact query on the cloud's own positions
                        const Eigen::Vector3f p = cloud.Local(original);
                        grid.KnnQuery(p, options.knn, scratch.exact);
                        for (const Neighbour& nb : scratch.exact)
                            m.Add(cloud.x[nb.index] - p.x(), cloud.y[nb.index] - p.y(), cloud.z[nb.index] - p.z());
                    }
                }
                neighbours += std::uint64_t(m.n);
                const PointNormal result = NormalFromMoments(m);
                zeroNormals += result.zero;
                cloud.nx[original] = result.normal.x();
                cloud.ny[original] = result.normal.y();
                cloud.nz[original] = result.normal.z();
                if (curvature) curvature[original] = result.curvature;
            }
            // One shared counter update per 256 cells keeps its cache line from bouncing.
            if ((++cellsSinceReport & 255) == 0) {
                const std::size_t done = cellsDone.fetch_add(256, std::memory_order_relaxed) + 256;
                if (reporter && progress) ReportProgress(progress, stage, double(done) / double(cellCount));
            }
        }
    }
    ReportProgress(progress, stage, 1.0);
    return {zeroNormals, neighbours};
}

std::size_t CountFinite(const PointCloud& cloud, int threads) {
    std::size_t finite = 0;
    const std::size_t n = cloud.Size();
#pragma omp parallel for num_threads(threads) reduction(+ : finite) schedule(static)
    for (std::size_t i = 0; i < n; ++i) finite += IsFinitePoint(cloud, i);
    return finite;
}

}  // namespace

double DefaultRadius(const NeighbourGrid& grid, const PointCloud& cloud, std::uint64_t seed) {
    const std::vector<std::uint32_t> sample = DefaultRadiusSample(cloud, grid.IndexedPoints(), seed);
    return MedianKthDistance(grid, cloud, sample, kDefaultRadiusNeighbour, omp_get_max_threads());
}

double DefaultRadius(const PointCloud& cloud, std::uint64_t seed, int threads) {
    threads = ThreadCount(threads);
    const std::size_t finite = CountFinite(cloud, threads);
    if (finite < 2) return 0;
    const double cellSize = GuessNeighbourDistance(cloud, finite, kDefaultRadiusNeighbour, threads);
    auto grid = NeighbourGrid::Build(cloud, cellSize, threads);
    if (!grid) grid = NeighbourGrid::Build(cloud, double(ComputeBounds(cloud).Extent().maxCoeff()) / 1000, threads);
    if (!grid) return 0;
    return DefaultRadius(*grid, cloud, seed);
}

Result<NormalSummary> EstimateNormals(PointCloud& cloud, const NormalOptions& options, const ProgressFn& progress) {
    if (!(options.radius >= 0) || !std::isfinite(options.radius))
        return Fail(fmt::format("radius must be a non-negative number, got {}", options.radius));
    if (options.knn < 0) return Fail(fmt::format("neighbour count must be positive, got {}", options.knn));
    if (options.maxNeighbours < 0)
        return Fail(fmt::format("maximum neighbour count must be 0 (no cap) or positive, got {}", options.maxNeighbours));
    if (options.knn > 0 && options.radius > 0) return Fail("give a radius or a neighbour count, not both");
    const int threads = ThreadCount(options.threads);
    const std::size_t n = cloud.Size();

    NormalSummary summary;
    summary.points = n;
    summary.knn = options.knn;
    const std::size_t finite = CountFinite(cloud, threads);
    summary.nonFinite = n - finite;

    // The grid first, the output columns after: its sort is the memory peak.
    const bool knnMode = options.knn > 0;
    double radius = options.radius;
    NeighbourGrid grid;
    if (finite > 0) {
        double cellSize = radius;
        if (cellSize == 0) {
            const int k = knnMode ? options.knn : kDefaultRadiusNeighbour;
            // 1.25: a guess a little large keeps the default radius within one cell.
            cellSize = 1.25 * GuessNeighbourDistance(cloud, finite, k, threads);
        }
        auto built = NeighbourGrid::Build(cloud, cellSize, threads, progress);
        LUCENT_TRY(built);
        grid = std::move(*built);
        if (!knnMode && radius == 0) {
            radius = DefaultRadius(grid, cloud, options.seed);
            summary.defaultRadius = true;
            // The guess was poor: rebuild with cells of the radius itself.
            if (radius > 0 && (radius > grid.CellSize() || radius < 0.5 * grid.CellSize())) {
                grid = NeighbourGrid();
                auto rebuilt = NeighbourGrid::Build(cloud, radius, threads, progress);
                LUCENT_TRY(rebuilt);
                grid = std::move(*rebuilt);
            }
        }
        summary.cellSize = grid.CellSize();
        summary.gridBytes = grid.MemoryBytes();
    } else if (!knnMode && radius == 0) {
        summary.defaultRadius = true;
    }
    summary.radius = knnMode ? 0.0 : radius;

    cloud.nx.assign(n, 0.f), cloud.ny.assign(n, 0.f), cloud.nz.assign(n, 0.f);
    float* curvature = nullptr;
    if (options.curvature) {
        auto& attributes = cloud.attributes;
        attributes.erase(std::remove_if(attributes.begin(), attributes.end(),
                                        [](const Attribute& a) { return a.name == "curvature"; }),
                         attributes.end());
        attributes.emplace_back("curvature", ScalarType::Float32, n);
        curvature = attributes.back().As<float>().data();
    }
    if (finite > 0) {
        const PassTotals totals = RunPass(grid, cloud, options, radius, curvature, threads, progress);
        summary.zeroNormals = totals.zeroNormals;
        summary.meanNeighbours = double(totals.neighbours) / double(finite);
    }
    summary.zeroNormals += summary.nonFinite;
    return summary;
}

std::size_t DropNonFinitePoints(PointCloud& cloud) {
    const std::size_t n = cloud.Size();
    std::vector<char> finite(n);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) kept += finite[i] = IsFinitePoint(cloud, i);
    if (kept == n) return 0;
    const auto compact = [&](auto& column) {  // in place, order kept
        if (column.empty()) return;
        std::size_t out = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (finite[i]) column[out++] = column[i];
        column.resize(out);
    };
    compact(cloud.x), compact(cloud.y), compact(cloud.z);
    compact(cloud.rgba);
    compact(cloud.nx), compact(cloud.ny), compact(cloud.nz);
    for (auto& a : cloud.attributes) std::visit(compact, a.values);
    return n - kept;
}

}  // namespace lucent::index
