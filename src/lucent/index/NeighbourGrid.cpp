#include "lucent/index/NeighbourGrid.h"

#include "lucent/core/RadixSort.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/core/Morton.h"

namespace lucent::index {
namespace {

constexpr std::uint32_t kEmptySlot = 0xFFFFFFFFu;

std::uint64_t Morton(CellCoord c) {
    return MortonCode3(std::uint64_t(c.x), std::uint64_t(c.y), std::uint64_t(c.z));
}

std::size_t HashSlot(std::uint64_t key, int bits) {
    return std::size_t((key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
}

int BitsFor(std::int32_t count) {  // bits needed for values 0 .. count - 1
    int bits = 0;
    while ((std::int64_t(1) << bits) < count) ++bits;
    return bits;
}

// Points of a run of quantised positions within sqrt(rSquared) of -(ox, oy, oz). AVX2
// (8 lanes) where the CPU has it; no FMA in either clone, so both count the same points.
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
std::uint32_t CountInRun(const std::uint16_t* qx, const std::uint16_t* qy, const std::uint16_t* qz, std::uint32_t n,
                         float ox, float oy, float oz, float rSquared) {
    std::uint32_t count = 0;
    for (std::uint32_t t = 0; t < n; ++t) {
        const float ex = float(qx[t]) + ox, ey = float(qy[t]) + oy, ez = float(qz[t]) + oz;
        count += ex * ex + ey * ey + ez * ez <= rSquared;
    }
    return count;
}

}  // namespace

Result<NeighbourGrid> NeighbourGrid::Build(const PointCloud& cloud, double cellSize, int threads,
                                           const ProgressFn& progress, const CancelToken* cancel, const Bounds* frame) {
    if (!(cellSize > 0) || !std::isfinite(cellSize))
        return Fail(fmt::format("cell size must be positive and finite, got {}", cellSize));
    const std::size_t n = cloud.Size();
    if (n >= std::size_t(kEmptySlot))
        return Fail(fmt::format("{} points is more than one index holds (4294967294)", n));
    if (threads <= 0) threads = omp_get_max_threads();
    if (IsCancelled(cancel)) return Fail("cancelled");

    NeighbourGrid grid;
    grid.x_ = cloud.x.data(), grid.y_ = cloud.y.data(), grid.z_ = cloud.z.data();
    grid.cellSize_ = cellSize;
    const std::string_view stage = "indexing";
    ReportProgress(progress, stage, 0.0);

    // Bounds of the finite points, and how many finite points each thread's chunk holds
    // (so that the key array can be filled in parallel, in input order).
    std::vector<std::size_t> finiteInChunk(std::size_t(threads) + 1, 0);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
    Eigen::Vector3f hi = -lo;
    // Both passes below split the points into the same `threads` slices, one per loop
    // iteration: the second must see the slices the first counted, whatever team
    // OpenMP gives each region.
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int slice = 0; slice < threads; ++slice) {
        const std::size_t t = std::size_t(slice);
        const std::size_t begin = n * t / std::size_t(threads), end = n * (t + 1) / std::size_t(threads);
        Eigen::Vector3f myLo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), myHi = -myLo;
        std::size_t finite = 0;
        for (std::size_t i = begin; i < end; ++i) {
            const Eigen::Vector3f p(cloud.x[i], cloud.y[i], cloud.z[i]);
            if (!p.allFinite()) continue;
            myLo = myLo.cwiseMin(p), myHi = myHi.cwiseMax(p);
            ++finite;
        }
        finiteInChunk[t + 1] = finite;
#pragma omp critical
        lo = lo.cwiseMin(myLo), hi = hi.cwiseMax(myHi);
    }
    for (int t = 0; t < threads; ++t) finiteInChunk[std::size_t(t) + 1] += finiteInChunk[std::size_t(t)];
    const std::size_t indexed = finiteInChunk[std::size_t(threads)];
    grid.skippedPoints_ = n - indexed;
    if (indexed == 0) {
        grid.cellStart_ = {0};
        grid.hashBits_ = 4;
        grid.brickSlots_.assign(16, kEmptySlot);
        ReportProgress(progress, stage, 1.0);
        return grid;
    }

    if (IsCancelled(cancel)) return Fail("cancelled");
    if (frame) lo = frame->min, hi = frame->max;
    grid.min_ = lo.cast<double>();
    const double invCell = 1.0 / cellSize;
    std::int32_t* perAxis[3] = {&grid.cellsPerAxis_.x, &grid.cellsPerAxis_.y, &grid.cellsPerAxis_.z};
    for (int a = 0; a < 3; ++a) {
        const double cells = std::floor((double(hi[a]) - double(lo[a])) * invCell) + 1;
        if (cells > kMaxCellsPerAxis)
            return Fail(fmt::format("cell size {} is too small for an extent of {} (more than {} cells along an axis)",
                                    cellSize, double(hi[a]) - double(lo[a]), kMaxCellsPerAxis));
        *perAxis[a] = std::int32_t(cells);
    }
    const CellCoord cellsPerAxis = grid.cellsPerAxis_;
    const int keyBits = 3 * std::max({BitsFor(cellsPerAxis.x), BitsFor(cellsPerAxis.y), BitsFor(cellsPerAxis.z), 1});

    // Morton keys of the finite points, in input order.
    std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>> keys(indexed);
    std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> order(indexed);
    const auto cellOf = [&](std::size_t i) {
        CellCoord c = grid.CellOf({cloud.x[i], cloud.y[i], cloud.z[i]});
        // The largest coordinate may round onto the far boundary.
        c.x = std::clamp(c.x, 0, cellsPerAxis.x - 1);
        c.y = std::clamp(c.y, 0, cellsPerAxis.y - 1);
        c.z = std::clamp(c.z, 0, cellsPerAxis.z - 1);
        return c;
    };
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int slice = 0; slice < threads; ++slice) {
        const std::size_t t = std::size_t(slice);
        const std::size_t begin = n * t / std::size_t(threads), end = n * (t + 1) / std::size_t(threads);
        std::size_t k = finiteInChunk[t];
        for (std::size_t i = begin; i < end; ++i) {
            if (!(std::isfinite(cloud.x[i]) && std::isfinite(cloud.y[i]) && std::isfinite(cloud.z[i]))) continue;
            keys[k] = Morton(cellOf(i));
            order[k] = std::uint32_t(i);
            ++k;
        }
    }
    if (IsCancelled(cancel)) return Fail("cancelled");
    ReportProgress(progress, stage, 0.2);
    RadixSortPairs(keys, order, keyBits, threads);
    if (IsCancelled(cancel)) return Fail("cancelled");
    ReportProgress(progress, stage, 0.6);

    // Cells: runs of equal keys, counted then written slice by slice.
    std::vector<std::size_t> cellsBefore(std::size_t(threads) + 1, 0);
    const auto startsCell = [&](std::size_t s) { return s == 0 || keys[s] != keys[s - 1]; };
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int slice = 0; slice < threads; ++slice) {
        const std::size_t t = std::size_t(slice);
        const std::size_t begin = indexed * t / std::size_t(threads), end = indexed * (t + 1) / std::size_t(threads);
        std::size_t cells = 0;
        for (std::size_t s = begin; s < end; ++s) cells += startsCell(s);
        cellsBefore[t + 1] = cells;
    }
    for (int t = 0; t < threads; ++t) cellsBefore[std::size_t(t) + 1] += cellsBefore[std::size_t(t)];
    const std::size_t cellCount = cellsBefore[std::size_t(threads)];
    grid.cellKeys_.resize(cellCount);
    grid.cellStart_.resize(cellCount + 1);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int slice = 0; slice < threads; ++slice) {
        const std::size_t t = std::size_t(slice);
        const std::size_t begin = indexed * t / std::size_t(threads), end = indexed * (t + 1) / std::size_t(threads);
        std::size_t c = cellsBefore[t];
        for (std::size_t s = begin; s < end; ++s)
            if (startsCell(s)) grid.cellKeys_[c] = keys[s], grid.cellStart_[c] = std::uint32_t(s), ++c;
    }
    grid.cellStart_[cellCount] = std::uint32_t(indexed);
    decltype(keys)().swap(keys);

    for (std::size_t c = 0; c < cellCount; ++c) {
        const std::uint64_t key = grid.cellKeys_[c];
        if (grid.bricks_.empty() || grid.bricks_.back().key != key >> 9) {
            grid.bricks_.emplace_back();
            grid.bricks_.back().key = key >> 9;
            grid.bricks_.back().firstCell = std::uint32_t(c);
        }
        grid.bricks_.back().occupied[(key >> 6) & 7] |= std::uint64_t(1) << (key & 63);
    }
    grid.hashBits_ = std::max(4, BitsFor(std::int32_t(2 * grid.bricks_.size())));
    grid.brickSlots_.assign(std::size_t(1) << grid.hashBits_, kEmptySlot);
    const std::size_t mask = grid.brickSlots_.size() - 1;
    for (std::size_t b = 0; b < grid.bricks_.size(); ++b) {
        std::size_t slot = HashSlot(grid.bricks_[b].key, grid.hashBits_);
        while (grid.brickSlots_[slot] != kEmptySlot) slot = (slot + 1) & mask;
        grid.brickSlots_[slot] = std::uint32_t(b);
    }
    if (IsCancelled(cancel)) return Fail("cancelled");
    ReportProgress(progress, stage, 0.7);

    // Quantised positions within each cell: packed per point in input order (reading the
    // columns front to back), then gathered in sorted order, one read per point (reading
    // the three columns there waited on three; scattering needed the inverse order first).
    LargeVector<std::uint64_t> packed(n);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        // The cell as its key was made (CellOf, clamped to the grid), inline.
        const float p[3] = {cloud.x[i], cloud.y[i], cloud.z[i]};
        const std::int32_t last[3] = {cellsPerAxis.x - 1, cellsPerAxis.y - 1, cellsPerAxis.z - 1};
        std::uint64_t q = 0;
        if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]))) {  // left out of the grid
            packed[i] = 0;
            continue;
        }
        for (int a = 0; a < 3; ++a) {
            const double t = (double(p[a]) - grid.min_[a]) * invCell;
            const double cell = std::clamp(std::floor(t), 0.0, double(last[a]));
            const double u = t - cell;
            q |= std::uint64_t(std::clamp(std::floor(u * double(kQuantSteps)), 0.0, double(kQuantSteps) - 1)) << (16 * a);
        }
        packed[i] = q;
    }
    if (IsCancelled(cancel)) return Fail("cancelled");
    grid.qx_.resize(indexed), grid.qy_.resize(indexed), grid.qz_.resize(indexed);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t s = 0; s < indexed; ++s) {
        const std::uint64_t q = packed[order[s]];
        grid.qx_[s] = std::uint16_t(q), grid.qy_[s] = std::uint16_t(q >> 16), grid.qz_[s] = std::uint16_t(q >> 32);
    }
    grid.sortedToOriginal_ = std::move(order);
    ReportProgress(progress, stage, 1.0);
    return grid;
}

std::size_t NeighbourGrid::MemoryBytes() const {
    return sortedToOriginal_.size() * (sizeof(std::uint32_t) + 3 * sizeof(std::uint16_t)) +
           cellKeys_.size() * sizeof(std::uint64_t) + cellStart_.size() * sizeof(std::uint32_t) +
           bricks_.size() * sizeof(Brick) + brickSlots_.size() * sizeof(std::uint32_t);
}

CellCoord NeighbourGrid::Coord(std::size_t cell) const {
    const std::uint64_t key = cellKeys_[cell];
    return {std::int32_t(CompactBits3(key)), std::int32_t(CompactBits3(key >> 1)), std::int32_t(CompactBits3(key >> 2))};
}


std::uint64_t NeighbourGrid::MortonKey(CellCoord c) { return Morton(c); }

std::int64_t NeighbourGrid::FindCell(CellCoord c) const {
    if (c.x < 0 || c.y < 0 || c.z < 0 || c.x >= cellsPerAxis_.x || c.y >= cellsPerAxis_.y || c.z >= cellsPerAxis_.z)
        return -1;
    return FindCellByKey(Morton(c));
}

// The popcnt instruction where the CPU has it (x86-64 baseline lacks it).
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("popcnt", "default")))
#endif
std::int64_t NeighbourGrid::FindCellByKey(std::uint64_t key) const {
    const std::uint64_t brickKey = key >> 9;
    const std::size_t mask = brickSlots_.size() - 1;
    for (std::size_t slot = HashSlot(brickKey, hashBits_);; slot = (slot + 1) & mask) {
        const std::uint32_t b = brickSlots_[slot];
        if (b == kEmptySlot) return -1;
        const Brick& brick = bricks_[b];
        if (brick.key != brickKey) continue;
        const unsigned word = unsigned(key >> 6) & 7, bit = unsigned(key & 63);
        const std::uint64_t bits = brick.occupied[word];
        if (!((bits >> bit) & 1)) return -1;
        // Rank among the brick's cells = occupied cells before it in Morton order.
        int rank = std::popcount(bits & ((std::uint64_t(1) << bit) - 1));
        for (unsigned w = 0; w < word; ++w) rank += std::popcount(brick.occupied[w]);
        return std::int64_t(brick.firstCell) + rank;
    }
}

void NeighbourGrid::VisitCellsInBox(CellCoord lo, CellCoord hi, std::vector<std::int64_t>& cells) const {
    cells.clear();
    lo.x = std::max(lo.x, 0), lo.y = std::max(lo.y, 0), lo.z = std::max(lo.z, 0);
    hi.x = std::min(hi.x, cellsPerAxis_.x - 1), hi.y = std::min(hi.y, cellsPerAxis_.y - 1),
    hi.z = std::min(hi.z, cellsPerAxis_.z - 1);
    if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return;
    const double boxCells = double(hi.x - lo.x + 1) * double(hi.y - lo.y + 1) * double(hi.z - lo.z + 1);
    if (boxCells > double(CellCount())) {  // cheaper to test every occupied cell
        for (std::size_t c = 0; c < CellCount(); ++c) {
            const CellCoord k = Coord(c);
            if (k.x >= lo.x && k.x <= hi.x && k.y >= lo.y && k.y <= hi.y && k.z >= lo.z && k.z <= hi.z)
                cells.push_back(std::int64_t(c));
        }
        return;
    }
    for (std::int32_t cz = lo.z; cz <= hi.z; ++cz)
        for (std::int32_t cy = lo.y; cy <= hi.y; ++cy)
            for (std::int32_t cx = lo.x; cx <= hi.x; ++cx)
                if (const std::int64_t c = FindCell({cx, cy, cz}); c >= 0) cells.push_back(c);
}

void NeighbourGrid::Gather(const Eigen::Vector3f& p, std::span<const std::int64_t> cells,
                           std::vector<Neighbour>& out) const {
    for (const std::int64_t c : cells)
        for (std::uint32_t s = cellStart_[std::size_t(c)]; s < cellStart_[std::size_t(c) + 1]; ++s) {
            const std::uint32_t i = sortedToOriginal_[s];
            const float dx = x_[i] - p.x(), dy = y_[i] - p.y(), dz = z_[i] - p.z();
            out.push_back({i, dx * dx + dy * dy + dz * dz});
        }
}

std::uint32_t NeighbourGrid::CountWithin(std::size_t cell, std::uint32_t s, double radius) const {
    LUCENT_CHECK(radius <= cellSize_);
    // In quantisation steps, relative to the lower corner of `cell`.
    const float steps = kQuantSteps;
    const float r = float(radius / cellSize_) * steps;
    const float rSquared = r * r;
    const float px = float(qx_[s]), py = float(qy_[s]), pz = float(qz_[s]);
    // A neighbour cell none of whose points can pass the test is not looked up: along an
    // axis, a point of the cell below lies at least p + 1 steps away, one of the cell
    // above at least steps - p. The gap's squared length is summed in float in the order
    // CountInRun sums a point's, and float rounding is monotonic, so every point such a
    // cell holds would sum to more than rSquared too: the count is unchanged.
    const float below[3] = {px + 1, py + 1, pz + 1}, above[3] = {steps - px, steps - py, steps - pz};
    const auto gap = [&](int d, int a) { return d < 0 ? below[a] : d > 0 ? above[a] : 0.f; };
    const auto reachable = [&](int dx, int dy, int dz) {
        const float gx = gap(dx, 0), gy = gap(dy, 1), gz = gap(dz, 2);
        return gx * gx + gy * gy + gz * gz <= rSquared;
    };
    std::uint32_t count = 0;
    ForEachCellAround(cell, 1, reachable, [&](std::size_t other, int dx, int dy, int dz) {
        const float ox = float(dx) * steps - px, oy = float(dy) * steps - py, oz = float(dz) * steps - pz;
        const std::uint32_t begin = cellStart_[other], end = cellStart_[other + 1];
        count += CountInRun(&qx_[begin], &qy_[begin], &qz_[begin], end - begin, ox, oy, oz, rSquared);
    });
    return count;
}

void NeighbourGrid::RadiusQuery(const Eigen::Vector3f& p, float radius, std::vector<Neighbour>& out) const {
    out.clear();
    if (!(radius >= 0) || IndexedPoints() == 0 || !p.allFinite()) return;
    // A point accepted in float arithmetic may lie a rounding error beyond the radius;
    // the margin keeps its cell inside the visited box.
    const float reach = radius * (1 + 1e-5f) + float(cellSize_) * 1e-6f;
    std::vector<std::int64_t> cells;
    VisitCellsInBox(CellOf(p - Eigen::Vector3f::Constant(reach)), CellOf(p + Eigen::Vector3f::Constant(reach)), cells);
    const float radiusSquared = radius * radius;
    for (const std::int64_t c : cells)
        for (std::uint32_t s = cellStart_[std::size_t(c)]; s < cellStart_[std::size_t(c) + 1]; ++s) {
            const std::uint32_t i = sortedToOriginal_[s];
            const float dx = x_[i] - p.x(), dy = y_[i] - p.y(), dz = z_[i] - p.z();
            const float d2 = dx * dx + dy * dy + dz * dz;
            if (d2 <= radiusSquared) out.push_back({i, d2});
        }
}

void NeighbourGrid::KnnQuery(const Eigen::Vector3f& p, int k, std::vector<Neighbour>& out) const {
    out.clear();
    if (k <= 0 || IndexedPoints() == 0 || !p.allFinite()) return;
    const auto nearer = [](const Neighbour& a, const Neighbour& b) {
        return a.distanceSquared < b.distanceSquared || (a.distanceSquared == b.distanceSquared && a.index < b.index);
    };
    const std::size_t want = std::size_t(k);
    std::vector<std::int64_t> cells;
    if (want >= IndexedPoints()) {
        VisitCellsInBox({0, 0, 0}, {cellsPerAxis_.x - 1, cellsPerAxis_.y - 1, cellsPerAxis_.z - 1}, cells);
        Gather(p, cells, out);
        std::sort(out.begin(), out.end(), nearer);
        return;
    }
    CellCoord centre = CellOf(p);
    centre.x = std::clamp(centre.x, 0, cellsPerAxis_.x - 1);
    centre.y = std::clamp(centre.y, 0, cellsPerAxis_.y - 1);
    centre.z = std::clamp(centre.z, 0, cellsPerAxis_.z - 1);
    const std::int32_t centreA[3] = {centre.x, centre.y, centre.z};
    const std::int32_t perAxis[3] = {cellsPerAxis_.x, cellsPerAxis_.y, cellsPerAxis_.z};
    const float inf = std::numeric_limits<float>::infinity();
    for (std::int32_t ring = 0;; ++ring) {
        // Add the shell of cells at Chebyshev distance `ring` from the centre cell.
        const double blockCells = std::pow(2.0 * ring + 1, 3);
        if (blockCells > 8.0 * double(CellCount())) {  // far from everything: scan all points
            out.clear();
            VisitCellsInBox({0, 0, 0}, {perAxis[0] - 1, perAxis[1] - 1, perAxis[2] - 1}, cells);
            Gather(p, cells, out);
            break;
        }
        cells.clear();
        for (std::int32_t dz = -ring; dz <= ring; ++dz)
            for (std::int32_t dy = -ring; dy <= ring; ++dy) {
                const bool fullRow = std::abs(dz) == ring || std::abs(dy) == ring;
                for (std::int32_t dx = -ring; dx <= ring; dx += (fullRow || ring == 0) ? 1 : 2 * ring)
                    if (const std::int64_t c = FindCell({centre.x + dx, centre.y + dy, centre.z + dz}); c >= 0)
                        cells.push_back(c);
            }
        Gather(p, cells, out);
        // Distance from p within which every point has been seen: to the nearest face of
        // the block that still has cells beyond it. Shrunk a little for rounding.
        float covered = inf;
        for (int a = 0; a < 3; ++a) {
            if (centreA[a] - ring > 0)
                covered = std::min(covered, float(double(p[a]) - (min_[a] + double(centreA[a] - ring) * cellSize_)));
            if (centreA[a] + ring < perAxis[a] - 1)
                covered = std::min(covered, float(min_[a] + double(centreA[a] + ring + 1) * cellSize_ - double(p[a])));
        }
        if (covered == inf) break;  // the block holds the whole grid
        covered = std::max(0.f, covered * (1 - 1e-5f));
        if (out.size() >= want) {
            std::nth_element(out.begin(), out.begin() + std::ptrdiff_t(want - 1), out.end(), nearer);
            if (out[want - 1].distanceSquared <= covered * covered) break;
        }
    }
    const std::size_t keep = std::min(want, out.size());
    std::partial_sort(out.begin(), out.begin() + std::ptrdiff_t(keep), out.end(), nearer);
    out.resize(keep);
}

}  // namespace lucent::index
