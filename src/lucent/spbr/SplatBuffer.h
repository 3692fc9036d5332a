#pragma once
// The points as every SPBR renderer reads them: packed, grouped by SPBR subset, and
// Morton-ordered within each group so that consecutive points hit nearby pixels.
//
// SPBR gives each point one random "first subset" f in [0, L_R). Opacity control
// gives it a multiplicity m (0..L_R): the point is drawn in the m distinct subsets
// f, f+1, ..., f+m-1 (mod L_R). A point is stored once whatever its m: points are
// sorted by (m, f, Morton code, global id), so the points of subset j with multiplicity
// m are the contiguous run of buckets f in [j-m+1, j] (one or two ranges with
// wrap-around). Duplicating points in memory instead would cost m copies.
//
// Partition independence: every random draw (f, the rounding of m, the splat sizes) is
// keyed on the point's global id (its index in the input after dropping non-finite
// points), and the Morton code is quantised in a box every part of a cloud can know. So
// a buffer built from any part of a cloud (a group of subsets, or the points of some of
// them) orders, draws and breaks depth ties among the points of a subset exactly as the
// whole cloud's buffer does: at equal depth the splat first in the order above wins.
//
// Memory: 28 bytes per stored point, plus (L_R + 1) offsets per distinct multiplicity.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Cancel.h"
#include "lucent/core/LargeVector.h"
#include "lucent/core/Morton.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"

namespace lucent::spbr {

struct Splat {
    float x, y, z;            // offset from the cloud origin
    std::uint32_t rgba;       // original colour C_org, 8-bit
    std::int16_t n[3];        // unit normal as snorm16; (0,0,0) = no normal
    std::uint16_t unused;
    std::uint32_t drawKey;    // PointDrawKey(global id): keys the splat-size draws
};
static_assert(sizeof(Splat) == 28);

struct MultiplicityGroup {
    int multiplicity = 1;
    std::vector<std::size_t> bucketStart;  // L_R + 1 offsets into SplatBuffer::splats
};

struct SplatBuffer {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    int repeat = 1;                        // L_R
    int subsetBegin = 0, subsetEnd = 1;    // the subsets whose points it holds: all of them by default
    bool hasNormals = false;
    LargeVector<Splat> splats;
    std::vector<MultiplicityGroup> groups;

    // Visits the contiguous ranges [begin, end) of splats drawn in subset j.
    template <class F>
    void ForEachRangeOfSubset(int j, F&& visit) const {
        for (const auto& g : groups) {
            const int first = j - g.multiplicity + 1;  // lowest first-subset drawn in j
            if (first >= 0) {
                visit(g.bucketStart[std::size_t(first)], g.bucketStart[std::size_t(j) + 1]);
            } else {  // wraps around: buckets [0, j] and [L_R + first, L_R)
                visit(g.bucketStart[0], g.bucketStart[std::size_t(j) + 1]);
                visit(g.bucketStart[std::size_t(repeat + first)], g.bucketStart[std::size_t(repeat)]);
            }
        }
    }

    // Point draws over the subsets it holds (all: the sum of multiplicities).
    std::size_t DrawCount() const;
    std::size_t MemoryBytes() const { return splats.size() * sizeof(Splat); }
};

// Which part of a cloud a buffer is built from, for rendering a cloud in parts (groups
// of subsets, out of core or across processes) with the image of the whole.
struct SplatBufferPart {
    // Global id of the cloud's point i: firstId + i, or ids[i] when ids is not empty
    // (ascending, like the input order).
    std::uint64_t firstId = 0;
    std::span<const std::uint64_t> ids;
    // The box (offsets from the cloud origin) the Morton code is quantised in; every part
    // of one cloud must use the same. Unset: the cloud's own bounds.
    std::optional<Bounds> mortonBounds;
    // Keep only the points drawn in at least one subset of [subsetBegin, subsetEnd);
    // subsetEnd <= 0: every subset.
    int subsetBegin = 0, subsetEnd = 0;
    // Not empty: the colour of each point in place of cloud.rgba (edges in their own colour).
    std::span<const std::uint32_t> rgba;
};

// The Morton code a buffer orders each bucket by: 16 bits per axis in a box, the same
// for all parts of a cloud (SplatBufferPart::mortonBounds).
class MortonOfPosition {
public:
    static constexpr int kAxisBits = 16;
    static constexpr int kBits = 3 * kAxisBits;
    explicit MortonOfPosition(const Bounds& bounds)
        : lo_(bounds.Empty() ? Eigen::Vector3f::Zero() : bounds.min),
          scale_(kCells / (bounds.Empty() ? 1.f : std::max(bounds.Extent().maxCoeff(), 1e-30f))) {}
    std::uint64_t operator()(float x, float y, float z) const {
        const auto q = [&](float v, float l) { return std::uint64_t(std::clamp((v - l) * scale_, 0.f, kCells)); };
        return MortonCode3(q(x, lo_.x()), q(y, lo_.y()), q(z, lo_.z()));
    }

private:
    static constexpr float kCells = float((std::uint32_t(1) << kAxisBits) - 1);
    Eigen::Vector3f lo_;
    float scale_;
};

// The splat of one point as a buffer stores it (`normal`: 3 floats, or null for none).
// Built from the same point and id, it is the same splat in every part of a cloud.
Splat MakeSplat(float x, float y, float z, std::uint32_t rgba, const float* normal, std::uint64_t globalId);

// Sorts each bucket [bucketStart[b], bucketStart[b + 1]) of `splats` stably by Morton
// code: the order within a bucket every buffer has, given its points in input order.
// Scratch: 52 bytes per point of the largest bucket, per thread.
void SortBucketsByMorton(Splat* splats, std::span<const std::size_t> bucketStart, const MortonOfPosition& morton,
                         int threads);

// Builds the buffer. `multiplicity` is empty (every point drawn once) or one value per
// point in [0, repeat]. The subset of each point depends only on (seed, global id), so
// the buffer, and every image rendered from it, is the same for any thread count.
// `cancel` is checked between the passes over the points (a pass runs to its end); once
// it is seen the call returns an empty buffer, SplatBuffer{} (no splats, no groups).
// An uncancelled build of an empty cloud also has no splats: check the token.
SplatBuffer BuildSplatBuffer(const PointCloud& cloud, std::span<const std::uint16_t> multiplicity, int repeat,
                             std::uint64_t seed, const ProgressFn& progress = {}, const SplatBufferPart& part = {},
                             const CancelToken* cancel = nullptr);

// The first subset f of the point with this global id (it is drawn in f .. f + m - 1).
std::uint32_t FirstSubsetOf(std::uint64_t seed, std::uint64_t globalId, int repeat);

}  // namespace lucent::spbr
