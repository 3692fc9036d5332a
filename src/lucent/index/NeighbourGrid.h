#pragma once
// A voxel grid made for fixed-radius neighbourhoods on scanned surfaces.
//
// Points are sorted by the Morton code of their cell (cell size h, chosen about the
// query radius), so the points of a cell, and mostly those of its neighbours, lie
// next to each other in memory. Each indexed point keeps a 16-bit-per-axis position
// inside its cell (resolution h / 65536) in that sorted order; that compact copy is
// what the normal kernel reads. Exact queries (RadiusQuery, KnnQuery) read the
// caller's float columns instead, so they match brute force bit for bit.
//
// Cells are found through bricks of 8x8x8 cells (a Morton prefix): a small hash table
// of bricks, each with a 512-bit occupancy mask whose popcount ranks a cell among the
// brick's cells, which are contiguous in Morton order. The table stays in cache even
// for 10^8 points, unlike a hash of cells.
//
// Memory: 10 bytes per indexed point (4 for the sorted-to-original index, 6 for the
// quantised position) plus 12 bytes per occupied cell and ~90 per brick (on scans,
// about 2 bytes per point in all). Building needs 24 bytes per point more for the sort,
// released before Build returns.
//
// Lifetime: the grid reads the cloud's x, y, z columns; the cloud must outlive the
// grid and its positions must not change. Queries are const and may run concurrently.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Cancel.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/index/HugePageAllocator.h"

namespace lucent::index {

struct Neighbour {
    std::uint32_t index;    // into the cloud's columns
    float distanceSquared;  // in the cloud's units squared, computed in float as (x - px)^2 + ...
};

// Integer coordinates of a cell; cell (i, j, k) covers [min + i h, min + (i + 1) h) on each axis.
struct CellCoord {
    std::int32_t x = 0, y = 0, z = 0;
};

class NeighbourGrid {
public:
    static constexpr int kMaxCellsPerAxis = 1 << 21;  // 63-bit Morton codes
    static constexpr float kQuantSteps = 65536.f;      // positions within a cell, per axis

    NeighbourGrid() = default;

    // Indexes every point with finite coordinates (the others are left out and counted).
    // cellSize is in the cloud's units; threads = 0 uses OpenMP's default. Fails when
    // cellSize is not positive or the cloud would need more than kMaxCellsPerAxis cells
    // along an axis, or holds 2^32 points or more. `cancel` is checked between the passes
    // over the points (each runs to its end); once seen, Build fails with "cancelled".
    // `frame`, when given, places the cells instead of the points' own bounds: cell (0,0,0)
    // starts at frame->min, and the grid spans to frame->max (the points must lie inside).
    // A part of a cloud (a tile with its halo) indexed in the whole cloud's frame has the
    // whole grid's cells, quantised positions and, with its points in the whole cloud's
    // order, the same first point per cell.
    static Result<NeighbourGrid> Build(const PointCloud& cloud, double cellSize, int threads = 0,
                                       const ProgressFn& progress = {}, const CancelToken* cancel = nullptr,
                                       const Bounds* frame = nullptr);

    // Every indexed point within `radius` of p (distance <= radius), in grid order.
    void RadiusQuery(const Eigen::Vector3f& p, float radius, std::vector<Neighbour>& out) const;
    // The k nearest indexed points to p, nearest first (ties by index). Fewer when the
    // grid holds fewer than k points.
    void KnnQuery(const Eigen::Vector3f& p, int k, std::vector<Neighbour>& out) const;

    // Indexed points within `radius` (at most one cell size) of sorted point s, which
    // lies in `cell`, s included; from the quantised positions, so exact to 1/65536 of a
    // cell. Reads the 27 cells around `cell` in grid order: cheap enough to call per cell.
    std::uint32_t CountWithin(std::size_t cell, std::uint32_t s, double radius) const;

    double CellSize() const { return cellSize_; }
    std::size_t IndexedPoints() const { return sortedToOriginal_.size(); }
    std::size_t SkippedPoints() const { return skippedPoints_; }  // non-finite coordinates
    std::size_t CellCount() const { return cellKeys_.size(); }
    std::size_t MemoryBytes() const;

    // The layout the normal kernel walks. Cell c holds sorted points
    // [CellBegin(c), CellBegin(c + 1)); cells are in Morton order.
    std::uint32_t CellBegin(std::size_t cell) const { return cellStart_[cell]; }
    CellCoord Coord(std::size_t cell) const;
    // Index of the cell at `coord`, or -1 when that cell holds no point.
    std::int64_t FindCell(CellCoord coord) const;
    // The same by Morton code, for walks that step codes with MortonStep instead of
    // encoding each coordinate; the coordinate must lie inside CellsPerAxis().
    std::int64_t FindCellByKey(std::uint64_t key) const;
    static std::uint64_t MortonKey(CellCoord coord);
    // The code of the cell one step (+1 or -1) along axis 0, 1 or 2; modular, so a step
    // below 0 and back returns to the same code.
    static std::uint64_t MortonStep(std::uint64_t key, int axis, int step) {
        const std::uint64_t mask = 0x1249249249249249ull << axis;
        const std::uint64_t bits = step > 0 ? ((key | ~mask) + 1) & mask : ((key & mask) - 1) & mask;
        return (key & ~mask) | bits;
    }
    std::uint64_t CellKey(std::size_t cell) const { return cellKeys_[cell]; }
    // Calls visit(other, dx, dy, dz) for every occupied cell within `reach` cells of
    // `cell` along each axis (a block of (2 reach + 1)^3), in z, y, x order. The walk
    // steps Morton codes, cheaper than encoding each cell.
    template <class F>
    void ForEachCellAround(std::size_t cell, int reach, F&& visit) const {
        ForEachCellAround(cell, reach, [](int, int, int) { return true; }, visit);
    }
    // The same, looking up only the cells at offsets for which wanted(dx, dy, dz) holds
    // (the lookup is most of the cost of an empty or far cell).
    template <class W, class F>
    void ForEachCellAround(std::size_t cell, int reach, W&& wanted, F&& visit) const {
        const CellCoord coord = Coord(cell);
        std::uint64_t keyZ = CellKey(cell);
        for (int i = 0; i < reach; ++i) keyZ = MortonStep(keyZ, 2, -1);
        for (int dz = -reach; dz <= reach; ++dz, keyZ = MortonStep(keyZ, 2, +1)) {
            std::uint64_t keyY = keyZ;
            for (int i = 0; i < reach; ++i) keyY = MortonStep(keyY, 1, -1);
            for (int dy = -reach; dy <= reach; ++dy, keyY = MortonStep(keyY, 1, +1)) {
                if (unsigned(coord.z + dz) >= unsigned(cellsPerAxis_.z) || unsigned(coord.y + dy) >= unsigned(cellsPerAxis_.y))
                    continue;
                std::uint64_t key = keyY;
                for (int i = 0; i < reach; ++i) key = MortonStep(key, 0, -1);
                for (int dx = -reach; dx <= reach; ++dx, key = MortonStep(key, 0, +1)) {
                    if (unsigned(coord.x + dx) >= unsigned(cellsPerAxis_.x) || !wanted(dx, dy, dz)) continue;
                    if (const std::int64_t other = FindCellByKey(key); other >= 0) visit(std::size_t(other), dx, dy, dz);
                }
            }
        }
    }
    // Local position of sorted point s within its cell, in units of the cell size, [0, 1).
    Eigen::Vector3f LocalPosition(std::size_t s) const {
        return {(float(qx_[s]) + 0.5f) / kQuantSteps, (float(qy_[s]) + 0.5f) / kQuantSteps,
                (float(qz_[s]) + 0.5f) / kQuantSteps};
    }
    std::span<const std::uint16_t> QuantX() const { return qx_; }
    std::span<const std::uint16_t> QuantY() const { return qy_; }
    std::span<const std::uint16_t> QuantZ() const { return qz_; }
    std::uint32_t OriginalIndex(std::size_t s) const { return sortedToOriginal_[s]; }
    std::span<const std::uint32_t> SortedToOriginal() const { return sortedToOriginal_; }
    // Cell coordinates of a point (may lie outside the grid's cell range). Inline: the
    // build calls it once per point.
    CellCoord CellOf(const Eigen::Vector3f& p) const {
        const double invCell = 1.0 / cellSize_;
        const auto axis = [&](float v, double lo) {
            const double c = std::floor((double(v) - lo) * invCell);
            return std::int32_t(std::clamp(c, -2.0 * kMaxCellsPerAxis, 2.0 * kMaxCellsPerAxis));
        };
        return {axis(p.x(), min_.x()), axis(p.y(), min_.y()), axis(p.z(), min_.z())};
    }
    // Cells along each axis; the grid's cell coordinates run from 0 to this minus 1.
    CellCoord CellsPerAxis() const { return cellsPerAxis_; }
    // Lower corner of cell (0, 0, 0), in the cloud's local frame.
    const Eigen::Vector3d& Min() const { return min_; }

private:
    void VisitCellsInBox(CellCoord lo, CellCoord hi, std::vector<std::int64_t>& cells) const;
    void Gather(const Eigen::Vector3f& p, std::span<const std::int64_t> cells,
                std::vector<Neighbour>& out) const;

    const float* x_ = nullptr;  // the cloud's columns
    const float* y_ = nullptr;
    const float* z_ = nullptr;
    double cellSize_ = 0;
    Eigen::Vector3d min_ = Eigen::Vector3d::Zero();
    CellCoord cellsPerAxis_{};
    std::size_t skippedPoints_ = 0;

    LargeVector<std::uint32_t> sortedToOriginal_;
    LargeVector<std::uint16_t> qx_, qy_, qz_;
    struct Brick {
        std::uint64_t key = 0;          // cell Morton code >> 9
        std::uint32_t firstCell = 0;    // index of the brick's first occupied cell
        std::uint64_t occupied[8] = {};  // bit (cell Morton code & 511)
    };
    LargeVector<std::uint64_t> cellKeys_;   // Morton codes, ascending
    LargeVector<std::uint32_t> cellStart_;  // CellCount() + 1 entries
    std::vector<Brick> bricks_;             // in Morton order
    std::vector<std::uint32_t> brickSlots_; // open addressing: brick index, or empty
    int hashBits_ = 0;
};

}  // namespace lucent::index
