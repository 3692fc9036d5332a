#pragma once
// The points as the CPU renderer reads them: packed, grouped by SPBR subset, and
// Morton-ordered within each group so that consecutive points hit nearby pixels.
//
// SPBR gives each point one random "first subset" f in [0, L_R). Opacity control
// gives it a multiplicity m (0..L_R): the point is drawn in the m distinct subsets
// f, f+1, ..., f+m-1 (mod L_R). A point is stored once whatever its m: points are
// sorted by (m, f, Morton code), so the points of subset j with multiplicity m are the
// contiguous run of buckets f in [j-m+1, j] (one or two ranges with wrap-around).
// Duplicating points in memory instead would cost m copies of 24 bytes.
//
// Memory: 24 bytes per stored point, plus (L_R + 1) offsets per distinct multiplicity.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/LargeVector.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"

namespace lucent::spbr {

struct Splat {
    float x, y, z;            // offset from the cloud origin
    std::uint32_t rgba;       // original colour C_org, 8-bit
    std::int16_t n[3];        // unit normal as snorm16; (0,0,0) = no normal
    std::uint16_t unused;     // keeps the record 24 bytes, 8-byte aligned
};
static_assert(sizeof(Splat) == 24);

struct MultiplicityGroup {
    int multiplicity = 1;
    std::vector<std::size_t> bucketStart;  // L_R + 1 offsets into SplatBuffer::splats
};

struct SplatBuffer {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    int repeat = 1;                        // L_R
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

    // Total draws over all subsets: sum of multiplicities.
    std::size_t DrawCount() const;
    std::size_t MemoryBytes() const { return splats.size() * sizeof(Splat); }
};

// Builds the buffer. `multiplicity` is empty (every point drawn once) or one value per
// point in [0, repeat]. The subset of each point depends only on (seed, point index),
// so the buffer, and every image rendered from it, is the same for any thread count.
SplatBuffer BuildSplatBuffer(const PointCloud& cloud, std::span<const std::uint16_t> multiplicity, int repeat,
                             std::uint64_t seed, const ProgressFn& progress = {});

}  // namespace lucent::spbr
