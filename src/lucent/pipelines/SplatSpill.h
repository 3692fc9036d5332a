#pragma once
// The splats of every drawn point of a cloud in a temporary file, for an out-of-core
// render whose subsets go in several groups: one pass over the input writes them, and
// each group reads its own instead of parsing the input again.
//
// The file is the whole cloud's splat buffer without the Morton sort: buckets by
// (multiplicity m, first subset f), ascending, and in each bucket the points in global
// id order. Whether a point is drawn in a group of subsets depends on (m, f) alone, so a
// group's points are whole buckets, at most two runs of the file per m; sorting each
// loaded bucket stably by Morton code (spbr::SortBucketsByMorton) gives the buffer
// spbr::BuildSplatBuffer builds for that group, splat for splat.
//
// Disk: 28 bytes per drawn point (one spbr::Splat). Memory: 8 bytes per bucket, L_R^2
// buckets, while writing a bounded buffer per bucket, and for a group its splats (28
// bytes a point) and the sort's scratch (52 bytes per point of its largest bucket, per
// thread).
#include <cstdint>
#include <span>
#include <vector>

#include "lucent/core/LargeVector.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/io/TemporaryFile.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/spbr/SplatBuffer.h"

namespace lucent::pipelines {

// Whether a point of multiplicity m (1..repeat) and first subset f is drawn in the
// subsets [b, e): f .. f + m - 1 (mod repeat) meets them, as spbr::BuildSplatBuffer keeps it.
inline bool DrawnIn(int m, int f, int repeat, int b, int e) { return (f >= b && f < e) || (b - f + repeat) % repeat < m; }

class SplatSpill {
public:
    // The layout: the points of each bucket, from the multiplicities by global id
    // (values above `repeat` count as `repeat`, as the buffer clamps them). Only the
    // buckets drawn in `share` (every subset by default) hold points: a rank keeps its own.
    // `globalIds`, where not empty: the id each point's subsets and splat are drawn by, in
    // place of its index (a clipped cloud's, ascending); it must outlive the spill.
    SplatSpill(std::span<const std::uint16_t> multiplicity, int repeat, std::uint64_t seed, int threads,
               SubsetShare share = {}, std::span<const std::uint64_t> globalIds = {});

    std::uint64_t Points() const { return start_.back(); }  // drawn at least once
    std::uint64_t Bytes() const { return Points() * sizeof(spbr::Splat); }
    // The points of the group of subsets [b, e), and of its largest bucket.
    std::uint64_t PointsIn(int b, int e) const;
    std::uint64_t LargestBucketIn(int b, int e) const;

    // Writing, in one pass over the input: Open, Add every block of finite points in id
    // order, Finish. `bufferBytes` bounds the write buffers. colour: the points' own
    // rgba, else uniform grey (200, 200, 200). OpenInMemory: the splats are kept in
    // memory instead (28 bytes a point), for when they fit in one group.
    Result<void> Open(io::TemporaryFile file, std::uint64_t bufferBytes);
    void OpenInMemory();
    Result<void> Add(const PointCloud& block, std::uint64_t firstId, std::span<const std::uint16_t> multiplicity,
                     bool colour, int threads);
    Result<void> Finish();

    // In memory, from several sources (MPI ranks) at once: source s sends the points with
    // ids [idStarts[s], idStarts[s + 1]), in id order; AddFrom places each where one
    // pass in id order would have (after OpenInMemory, instead of Add).
    void PlaceBySource(std::span<const std::uint16_t> multiplicity, std::span<const std::uint64_t> idStarts, int threads);
    Result<void> AddFrom(int source, std::span<const std::uint64_t> ids, std::span<const spbr::Splat> splats,
                         std::span<const std::uint16_t> multiplicity);
    bool InMemory() const { return inMemory_; }

    // The splat buffer of the group [b, e) (spbr::SplatBufferPart with mortonBounds). In
    // memory, the splats move into the buffer: one Load of every subset.
    Result<spbr::SplatBuffer> Load(int b, int e, const Bounds& mortonBounds, const Eigen::Vector3d& origin,
                                   bool hasNormals, int threads);

private:
    std::size_t Bucket(int m, int f) const { return std::size_t(m - 1) * std::size_t(repeat_) + std::size_t(f); }
    bool Drawn(int m, int f, int b, int e) const;
    std::uint64_t Key(std::uint64_t id) const { return globalIds_.empty() ? id : globalIds_[std::size_t(id)]; }
    Result<void> Flush(std::size_t bucket);

    int repeat_;
    std::uint64_t seed_;
    SubsetShare share_;
    std::span<const std::uint64_t> globalIds_;
    std::vector<std::uint64_t> start_;  // L_R^2 + 1 offsets in points, by bucket
    io::TemporaryFile file_;
    bool inMemory_ = false;
    LargeVector<spbr::Splat> memory_;  // in memory: every bucket, in file order
    std::vector<std::uint64_t> written_;             // points written per bucket
    int sources_ = 0;
    // By source, at k * sources_ + s: where bucket k's points from source s start, and
    // where the next one goes.
    std::vector<std::uint64_t> sourceStart_, sourceNext_;
    std::vector<std::vector<spbr::Splat>> pending_;  // per bucket, flushed when full
    std::size_t pendingCapacity_ = 0;
    std::vector<std::uint32_t> blockBucket_;         // per point of the block being added
    std::vector<spbr::Splat> blockSplat_;
};

}  // namespace lucent::pipelines
