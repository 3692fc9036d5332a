#include "lucent/index/NormalEstimation.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/index/KthDistanceNearQueries.h"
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
    return GuessNeighbourDistanceFromSubsample(NeighbourDistanceSubsample(cloud, finitePoints), finitePoints, k, threads);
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

// Candidates gathered for one query cell, as floats relative to its lower corner.
struct Candidates {
    std::vector<float> px, py, pz;
    std::size_t count = 0, ownBegin = 0, ownEnd = 0;  // [ownBegin, ownEnd): the cell's own points
};

struct Scratch {
    std::vector<BlockCell> cells;                         // the block's occupied cells
    Candidates block, wide;                               // reach 1 (or the radius), and wider for knn
    std::vector<std::pair<float, std::uint32_t>> ranked;  // (distance^2, candidate) for capped / knn
    std::vector<std::uint32_t> pending;                   // knn: own points not settled yet
    std::vector<Neighbour> exact;                         // knn fallback
};

struct PassTotals {
    std::size_t zeroNormals = 0;
    std::uint64_t neighbours = 0;
    bool cancelled = false;  // cells were skipped: the normals are incomplete
};

// Gathers the points of every cell within `reach` cells of `cell` (a block of
// (2 reach + 1)^3 cells) into `out`, decoded relative to the cell's lower corner.
void GatherBlock(const NeighbourGrid& grid, std::size_t cell, int reach, Scratch& scratch, Candidates& out) {
    const float h = float(grid.CellSize());
    const float quantToLocal = h / NeighbourGrid::kQuantSteps;
    // Find the block's cells first, so the candidate arrays are sized once.
    scratch.cells.clear();
    std::size_t capacity = 0;
    grid.ForEachCellAround(cell, reach, [&](std::size_t other, int dx, int dy, int dz) {
        scratch.cells.push_back({other, dx, dy, dz});
        capacity += grid.CellBegin(other + 1) - grid.CellBegin(other);
    });
    if (out.px.size() < capacity) out.px.resize(capacity), out.py.resize(capacity), out.pz.resize(capacity);
    const auto qx = grid.QuantX(), qy = grid.QuantY(), qz = grid.QuantZ();
    out.count = 0;
    for (const BlockCell& b : scratch.cells) {
        const float ox = float(b.dx) * h + 0.5f * quantToLocal, oy = float(b.dy) * h + 0.5f * quantToLocal,
                    oz = float(b.dz) * h + 0.5f * quantToLocal;
        const bool own = b.dx == 0 && b.dy == 0 && b.dz == 0;
        if (own) out.ownBegin = out.count;
        const std::uint32_t begin = grid.CellBegin(b.cell), end = grid.CellBegin(b.cell + 1);
        // Every point of the cell: a plain loop the compiler vectorises beats filtering
        // here, since the kernels test the distance anyway.
        Decode(qx.data() + begin, end - begin, quantToLocal, ox, out.px.data() + out.count);
        Decode(qy.data() + begin, end - begin, quantToLocal, oy, out.py.data() + out.count);
        Decode(qz.data() + begin, end - begin, quantToLocal, oz, out.pz.data() + out.count);
        out.count += end - begin;
        if (own) out.ownEnd = out.count;
    }
}

// Distance from a point of the cell (local position, relative to its lower corner)
// within which a block of `reach` cells around the cell holds every point: to the
// nearest block face that has grid cells beyond it.
float CoveredDistance(const NeighbourGrid& grid, CellCoord coord, const float local[3], int reach) {
    const float h = float(grid.CellSize());
    const CellCoord perAxis = grid.CellsPerAxis();
    const std::int32_t c[3] = {coord.x, coord.y, coord.z}, n[3] = {perAxis.x, perAxis.y, perAxis.z};
    float covered = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (c[a] - reach > 0) covered = std::min(covered, local[a] + float(reach) * h);
        if (c[a] + reach < n[a] - 1) covered = std::min(covered, float(reach + 1) * h - local[a]);
    }
    return covered;
}

// Ranks the candidates within `limit` of (x0, y0, z0) by (distance, position in grid
// order), so the chosen set is deterministic, and keeps the `keep` nearest at the front
// of `ranked` (a scratch buffer that only grows). Returns how many were within the limit.
std::size_t RankNearest(const Candidates& c, float x0, float y0, float z0, float limitSquared, std::size_t keep,
                        std::vector<std::pair<float, std::uint32_t>>& ranked) {
    // Branch-free compaction: whether a candidate is in is unpredictable.
    if (ranked.size() < c.count + 1) ranked.resize(c.count + 1);
    std::size_t n = 0;
    for (std::size_t j = 0; j < c.count; ++j) {
        const float dx = c.px[j] - x0, dy = c.py[j] - y0, dz = c.pz[j] - z0;
        const float d2 = dx * dx + dy * dy + dz * dz;
        ranked[n] = {d2, std::uint32_t(j)};
        n += d2 <= limitSquared;
    }
    if (n > keep) std::nth_element(ranked.begin(), ranked.begin() + std::ptrdiff_t(keep - 1), ranked.begin() + std::ptrdiff_t(n));
    return n;
}

// The moments of the `keep` nearest that RankNearest left at the front of `ranked`
// (it must have found at least that many).
Moments RankedMoments(const Candidates& c, float x0, float y0, float z0, std::size_t keep,
                      const std::vector<std::pair<float, std::uint32_t>>& ranked) {
    Moments m;
    for (std::size_t r = 0; r < keep; ++r) {
        const std::uint32_t j = ranked[r].second;
        m.Add(c.px[j] - x0, c.py[j] - y0, c.pz[j] - z0);
    }
    return m;
}

// Cell boundaries (from 0 to the cell count) of rounds of whole cells holding at most
// `points` sorted points each, or one cell where a single cell holds more.
std::vector<std::size_t> PlanRounds(const NeighbourGrid& grid, std::size_t points) {
    std::vector<std::size_t> starts = {0};
    const std::size_t cells = grid.CellCount();
    while (starts.back() < cells) {
        const std::size_t begin = starts.back(), limit = grid.CellBegin(begin) + points;
        std::size_t lo = begin + 1, hi = cells;  // the last end within the limit, by bisection
        while (lo < hi) {
            const std::size_t mid = lo + (hi - lo + 1) / 2;
            if (grid.CellBegin(mid) <= limit) lo = mid;
            else hi = mid - 1;
        }
        starts.push_back(lo);
    }
    return starts;
}

// One cell's result for each of its points, in grid order.
struct GridOrderResult {
    float nx, ny, nz, curvature;
};

struct CellCounts {
    std::size_t zeroNormals = 0;
    std::uint64_t neighbours = 0;
};

// What every cell of a pass shares: the neighbourhood rule and the points wanted.
struct CellPass {
    const NeighbourGrid& grid;
    const PointCloud& cloud;
    bool knnMode;
    int knn;
    int block;  // the reach of the gathered block, in cells
    float radiusSquared;
    std::size_t cap;  // the most neighbours (ball) or K (knn)
    // knn: 1.1 x the guessed K-th neighbour distance (the cell is 1.25 x it).
    float tightReach;
    std::size_t rangeBegin, rangeEnd;  // the points wanted, in the cloud's order
    bool wholeCloud;

    static constexpr int kMaxReach = 4;  // knn: blocks widen up to this reach before an exact query

    bool Wanted(std::uint32_t sorted) const {
        if (wholeCloud) return true;
        const std::uint32_t original = grid.OriginalIndex(sorted);
        return original >= rangeBegin && original < rangeEnd;
    }
    // A range: cells without a point of it are skipped before their block is gathered.
    bool CellWanted(std::size_t cell) const {
        for (std::uint32_t s = grid.CellBegin(cell); s < grid.CellBegin(cell + 1); ++s)
            if (Wanted(s)) return true;
        return false;
    }
};

void Store(const Moments& m, GridOrderResult& out, CellCounts& counts) {
    counts.neighbours += std::uint64_t(m.n);
    const PointNormal result = NormalFromMoments(m);
    counts.zeroNormals += result.zero;
    out = {result.normal.x(), result.normal.y(), result.normal.z(), result.curvature};
}

// Ball neighbourhoods: every point of the block within the radius, or the `cap` nearest
// of them where the ball holds more.
void EstimateBallCell(const CellPass& pass, std::size_t cell, Scratch& scratch, GridOrderResult* out,
                      CellCounts& counts) {
    GatherBlock(pass.grid, cell, pass.block, scratch, scratch.block);
    const Candidates& c = scratch.block;
    const std::uint32_t firstSorted = pass.grid.CellBegin(cell);
    for (std::size_t own = c.ownBegin; own < c.ownEnd; ++own) {
        if (!pass.Wanted(std::uint32_t(firstSorted + (own - c.ownBegin)))) continue;
        const float x0 = c.px[own], y0 = c.py[own], z0 = c.pz[own];
        Moments m = BallMoments(c.px.data(), c.py.data(), c.pz.data(), c.count, x0, y0, z0, pass.radiusSquared);
        if (pass.cap > 0 && m.n > float(pass.cap)) {
            const std::size_t inBall = RankNearest(c, x0, y0, z0, pass.radiusSquared, pass.cap, scratch.ranked);
            m = RankedMoments(c, x0, y0, z0, std::min(pass.cap, inBall), scratch.ranked);
        }
        Store(m, out[own - c.ownBegin], counts);
    }
}

// K nearest: settled once K candidates lie within the distance the block is known to be
// complete; in sparse places the block widens, once per cell, before an exact query.
void EstimateKnnCell(const CellPass& pass, std::size_t cell, Scratch& scratch, GridOrderResult* out,
                     CellCounts& counts) {
    const NeighbourGrid& grid = pass.grid;
    const std::size_t k = pass.cap;
    GatherBlock(grid, cell, 1, scratch, scratch.block);
    const Candidates& c = scratch.block;
    const CellCoord coord = grid.Coord(cell);
    const std::uint32_t firstSorted = grid.CellBegin(cell);
    scratch.pending.clear();
    for (std::size_t own = c.ownBegin; own < c.ownEnd; ++own) {
        if (!pass.Wanted(std::uint32_t(firstSorted + (own - c.ownBegin)))) continue;
        const float x0 = c.px[own], y0 = c.py[own], z0 = c.pz[own];
        const float local[3] = {x0, y0, z0};
        const float covered = CoveredDistance(grid, coord, local, 1);
        // Ranking first only the candidates within about the expected K-th distance keeps
        // the selection short; the full block is ranked only where that holds fewer than K.
        const float tight = std::min(covered, pass.tightReach);
        if (RankNearest(c, x0, y0, z0, tight * tight, k, scratch.ranked) >= k ||
            (tight < covered && RankNearest(c, x0, y0, z0, covered * covered, k, scratch.ranked) >= k))
            Store(RankedMoments(c, x0, y0, z0, k, scratch.ranked), out[own - c.ownBegin], counts);
        else
            scratch.pending.push_back(std::uint32_t(own));
    }
    for (int reach = 2; reach <= CellPass::kMaxReach && !scratch.pending.empty(); ++reach) {
        if (std::pow(2.0 * reach + 1, 3) > 8.0 * double(grid.CellCount())) break;
        GatherBlock(grid, cell, reach, scratch, scratch.wide);
        const Candidates& w = scratch.wide;
        std::size_t stillPending = 0;
        for (const std::uint32_t own : scratch.pending) {
            const float x0 = c.px[own], y0 = c.py[own], z0 = c.pz[own];
            const float local[3] = {x0, y0, z0};
            const float covered = CoveredDistance(grid, coord, local, reach);
            if (RankNearest(w, x0, y0, z0, covered * covered, k, scratch.ranked) >= k)
                Store(RankedMoments(w, x0, y0, z0, k, scratch.ranked), out[own - c.ownBegin], counts);
            else
                scratch.pending[stillPending++] = own;
        }
        scratch.pending.resize(stillPending);
    }
    for (const std::uint32_t own : scratch.pending) {  // an exact query on the cloud's positions
        const std::uint32_t original = grid.OriginalIndex(firstSorted + (own - c.ownBegin));
        const Eigen::Vector3f p = pass.cloud.Local(original);
        grid.KnnQuery(p, pass.knn, scratch.exact);
        Moments m;
        for (const Neighbour& nb : scratch.exact)
            m.Add(pass.cloud.x[nb.index] - p.x(), pass.cloud.y[nb.index] - p.y(), pass.cloud.z[nb.index] - p.z());
        Store(m, out[own - c.ownBegin], counts);
    }
}

// One pass over the grid's cells. The candidates of a cell (points of the cells within
// `block` cells of it) are gathered once into contiguous float arrays, relative to the
// cell's corner, and shared by all its points. options.cancel is polled once per chunk of
// kChunkCells cells; once it is seen, each thread skips the rest of its cells.
//
// The results land in grid order first, a round of cells at a time, and then reach the
// cloud's order in a pass of their own: stored in the cloud's order straight from the
// kernel, each store into a cloud in random order missed the TLB, and that cost about a
// third of the pass (a generated building, whose points are in random order).
PassTotals RunPass(const NeighbourGrid& grid, PointCloud& cloud, const NormalOptions& options, double radius,
                   float* curvature, int threads, const ProgressFn& progress) {
    const bool knnMode = options.knn > 0;
    const std::size_t rangeEnd = options.pointsEnd > 0 ? std::min(options.pointsEnd, cloud.Size()) : cloud.Size();
    const CellPass pass{grid,
                        cloud,
                        knnMode,
                        options.knn,
                        knnMode ? 1 : std::max(1, int(std::ceil(radius / grid.CellSize() - 1e-9))),
                        float(radius) * float(radius),
                        knnMode ? std::size_t(options.knn) : std::size_t(options.maxNeighbours),
                        float(grid.CellSize() / 1.25 * 1.1),
                        options.pointsBegin,
                        rangeEnd,
                        options.pointsBegin == 0 && rangeEnd == cloud.Size()};
    const std::size_t cellCount = grid.CellCount();
    std::atomic<std::size_t> cellsDone{0};
    const std::string_view stage = "estimating normals";
    std::size_t zeroNormals = 0;
    std::uint64_t neighbours = 0;
    constexpr std::size_t kChunkCells = 64;  // the schedule's chunk, from the round's first cell
    bool skipped = false;

    const std::vector<std::size_t> roundStarts = PlanRounds(grid, kNormalRoundPoints);
    std::size_t mostPoints = 0;
    for (std::size_t r = 0; r + 1 < roundStarts.size(); ++r)
        mostPoints = std::max<std::size_t>(mostPoints, grid.CellBegin(roundStarts[r + 1]) - grid.CellBegin(roundStarts[r]));
    LargeVector<GridOrderResult> results(mostPoints);

    for (std::size_t round = 0; round + 1 < roundStarts.size() && !skipped; ++round) {
        const std::size_t roundBegin = roundStarts[round], roundEnd = roundStarts[round + 1];
        const std::uint32_t roundFirstSorted = grid.CellBegin(roundBegin);
#pragma omp parallel num_threads(threads) reduction(+ : zeroNormals, neighbours) reduction(|| : skipped)
        {
            Scratch scratch;
            CellCounts counts;
            const bool reporter = omp_get_thread_num() == 0;
            std::size_t cellsSinceReport = 0;
#pragma omp for schedule(dynamic, kChunkCells)
            for (std::size_t cell = roundBegin; cell < roundEnd; ++cell) {
                if (!skipped && (cell - roundBegin) % kChunkCells == 0) skipped = IsCancelled(options.cancel);
                if (skipped || (!pass.wholeCloud && !pass.CellWanted(cell))) continue;
                GridOrderResult* out = results.data() + (grid.CellBegin(cell) - roundFirstSorted);
                if (knnMode) EstimateKnnCell(pass, cell, scratch, out, counts);
                else EstimateBallCell(pass, cell, scratch, out, counts);
                // One shared counter update per 256 cells keeps its cache line from bouncing.
                if ((++cellsSinceReport & 255) == 0) {
                    const std::size_t done = cellsDone.fetch_add(256, std::memory_order_relaxed) + 256;
                    if (reporter && progress) ReportProgress(progress, stage, double(done) / double(cellCount));
                }
            }
            zeroNormals += counts.zeroNormals, neighbours += counts.neighbours;
        }
        if (skipped) break;
        // Every wanted point in the round's cells got a result.
        const std::uint32_t roundEndSorted = grid.CellBegin(roundEnd);
#pragma omp parallel for num_threads(threads) schedule(static)
        for (std::size_t sorted = roundFirstSorted; sorted < roundEndSorted; ++sorted) {
            if (!pass.Wanted(std::uint32_t(sorted))) continue;
            const std::uint32_t original = grid.OriginalIndex(sorted);
            const GridOrderResult& r = results[sorted - roundFirstSorted];
            cloud.nx[original] = r.nx, cloud.ny[original] = r.ny, cloud.nz[original] = r.nz;
            if (curvature) curvature[original] = r.curvature;
        }
    }
    if (skipped) return {zeroNormals, neighbours, true};
    ReportProgress(progress, stage, 1.0);
    return {zeroNormals, neighbours, false};
}

std::size_t CountFinite(const PointCloud& cloud, int threads) {
    std::size_t finite = 0;
    const std::size_t n = cloud.Size();
#pragma omp parallel for num_threads(threads) reduction(+ : finite) schedule(static)
    for (std::size_t i = 0; i < n; ++i) finite += IsFinitePoint(cloud, i);
    return finite;
}

}  // namespace

std::size_t NeighbourDistanceStride(std::size_t finitePoints) {
    constexpr std::size_t kSubsample = 100000;
    return std::max<std::size_t>(1, finitePoints / kSubsample);
}

PointCloud NeighbourDistanceSubsample(const PointCloud& cloud, std::size_t finitePoints, std::uint64_t firstId) {
    const std::size_t stride = NeighbourDistanceStride(finitePoints);
    PointCloud sub;
    const std::size_t n = cloud.Size();
    for (std::size_t i = std::size_t((stride - firstId % stride) % stride); i < n; i += stride)
        if (IsFinitePoint(cloud, i)) sub.x.push_back(cloud.x[i]), sub.y.push_back(cloud.y[i]), sub.z.push_back(cloud.z[i]);
    return sub;
}

double GuessNeighbourDistanceFromSubsample(const PointCloud& sub, std::size_t finitePoints, int k, int threads) {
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

std::vector<std::uint64_t> DefaultRadiusSampleIds(std::uint64_t finitePoints, std::uint64_t seed) {
    std::vector<std::uint64_t> ids;
    std::uint64_t state = seed;
    if (finitePoints <= kDefaultRadiusSamples) {
        for (std::uint64_t i = 0; i < finitePoints; ++i) ids.push_back(i);
        return ids;
    }
    while (ids.size() < kDefaultRadiusSamples) ids.push_back(SplitMix64(state) % finitePoints);
    return ids;
}

double DefaultRadius(const NeighbourGrid& grid, const PointCloud& cloud, std::uint64_t seed) {
    const std::vector<std::uint32_t> sample = DefaultRadiusSample(cloud, grid.IndexedPoints(), seed);
    return MedianKthDistance(grid, cloud, sample, kDefaultRadiusNeighbour, omp_get_max_threads());
}

double DefaultRadius(const PointCloud& cloud, std::uint64_t seed, int threads, const CancelToken* cancel) {
    threads = ThreadCount(threads);
    if (IsCancelled(cancel)) return 0;
    const std::size_t finite = CountFinite(cloud, threads);
    if (finite < 2) return 0;
    const double cellSize = GuessNeighbourDistance(cloud, finite, kDefaultRadiusNeighbour, threads);
    if (finite > kDefaultRadiusSamples) {
        // Only the points around the sample, not a grid of every point; the same answer.
        const std::vector<std::uint32_t> sample = DefaultRadiusSample(cloud, finite, seed);
        if (const auto median = MedianKthDistanceNearQueries(cloud, sample, kDefaultRadiusNeighbour, 2 * cellSize, threads, cancel))
            return *median;
        if (IsCancelled(cancel)) return 0;
    }
    auto grid = NeighbourGrid::Build(cloud, cellSize, threads, {}, cancel);
    if (IsCancelled(cancel)) return 0;
    if (!grid) grid = NeighbourGrid::Build(cloud, double(ComputeBounds(cloud).Extent().maxCoeff()) / 1000, threads, {}, cancel);
    if (!grid || IsCancelled(cancel)) return 0;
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
    const auto cancelled = [&] { return IsCancelled(options.cancel); };
    if (cancelled()) return Fail("cancelled");

    NormalSummary summary;
    summary.points = n;
    summary.knn = options.knn;
    const std::size_t finite = CountFinite(cloud, threads);
    summary.nonFinite = n - finite;
    // A range (NormalOptions::pointsBegin): its non-finite points count as its zero normals.
    const std::size_t rangeBegin = std::min(options.pointsBegin, n);
    const std::size_t rangeEnd = options.pointsEnd > 0 ? std::clamp(options.pointsEnd, rangeBegin, n) : n;
    std::size_t rangeNonFinite = summary.nonFinite;
    if (rangeBegin > 0 || rangeEnd < n) {
        rangeNonFinite = 0;
        for (std::size_t i = rangeBegin; i < rangeEnd; ++i) rangeNonFinite += !IsFinitePoint(cloud, i);
    }
    summary.rangePoints = rangeEnd - rangeBegin - rangeNonFinite;

    // The grid first, the output columns after: its sort is the memory peak.
    const bool knnMode = options.knn > 0;
    double radius = options.radius;
    NeighbourGrid grid;
    if (finite > 0) {
        double cellSize = options.cellSize > 0 ? options.cellSize : radius;
        if (cellSize == 0) {
            const int k = knnMode ? options.knn : kDefaultRadiusNeighbour;
            // 1.25: a guess a little large keeps the default radius within one cell.
            cellSize = 1.25 * GuessNeighbourDistance(cloud, finite, k, threads);
        }
        if (cancelled()) return Fail("cancelled");
        auto built = NeighbourGrid::Build(cloud, cellSize, threads, progress, options.cancel, options.gridFrame);
        LUCENT_TRY(built);
        grid = std::move(*built);
        if (cancelled()) return Fail("cancelled");
        if (!knnMode && radius == 0) {
            radius = DefaultRadius(grid, cloud, options.seed);
            summary.defaultRadius = true;
            // The guess was poor: rebuild with cells of the radius itself.
            if (radius > 0 && (radius > grid.CellSize() || radius < 0.5 * grid.CellSize())) {
                grid = NeighbourGrid();
                if (cancelled()) return Fail("cancelled");
                auto rebuilt = NeighbourGrid::Build(cloud, radius, threads, progress, options.cancel, options.gridFrame);
                LUCENT_TRY(rebuilt);
                grid = std::move(*rebuilt);
            }
        }
        if (cancelled()) return Fail("cancelled");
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
        if (totals.cancelled) return Fail("cancelled");
        summary.zeroNormals = totals.zeroNormals;
        summary.neighbours = totals.neighbours;
        if (summary.rangePoints > 0) summary.meanNeighbours = double(totals.neighbours) / double(summary.rangePoints);
    }
    summary.zeroNormals += rangeNonFinite;
    return summary;
}

std::size_t DropNonFinitePoints(PointCloud& cloud, std::span<std::size_t> rangeEnds) {
    const std::size_t n = cloud.Size();
    std::vector<char> finite(n);
    std::size_t kept = 0;
    std::size_t range = 0;
    for (std::size_t i = 0; i < n; ++i) {
        for (; range < rangeEnds.size() && rangeEnds[range] <= i; ++range) rangeEnds[range] = kept;
        kept += finite[i] = IsFinitePoint(cloud, i);
    }
    for (; range < rangeEnds.size(); ++range) rangeEnds[range] = kept;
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
