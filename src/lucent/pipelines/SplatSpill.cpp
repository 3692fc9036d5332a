#include "lucent/pipelines/SplatSpill.h"

#include <algorithm>

#include <fmt/core.h>
#include <omp.h>

namespace lucent::pipelines {
namespace {

constexpr std::uint32_t kNotDrawn = ~std::uint32_t(0);

std::span<const std::byte> BytesOf(std::span<const spbr::Splat> splats) { return std::as_bytes(splats); }

}  // namespace

SplatSpill::SplatSpill(std::span<const std::uint16_t> multiplicity, int repeat, std::uint64_t seed, int threads,
                       SubsetShare share, std::span<const std::uint64_t> globalIds)
    : repeat_(repeat), seed_(seed), share_(share.end > 0 ? share : SubsetShare{0, repeat}), globalIds_(globalIds),
      file_(io::TemporaryFile()) {
    const std::size_t buckets = std::size_t(repeat) * std::size_t(repeat);
    std::vector<std::uint64_t> count(buckets, 0);
    const std::size_t n = multiplicity.size();
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
    {
        std::vector<std::uint64_t> mine(buckets, 0);
#pragma omp for schedule(static) nowait
        for (std::size_t id = 0; id < n; ++id) {
            const int m = std::min<int>(multiplicity[id], repeat);
            if (m == 0) continue;
            const int f = int(spbr::FirstSubsetOf(seed, Key(id), repeat));
            if (Drawn(m, f, share_.begin, share_.end)) ++mine[Bucket(m, f)];
        }
#pragma omp critical
        for (std::size_t k = 0; k < buckets; ++k) count[k] += mine[k];
    }
    start_.assign(buckets + 1, 0);
    for (std::size_t k = 0; k < buckets; ++k) start_[k + 1] = start_[k] + count[k];
}

bool SplatSpill::Drawn(int m, int f, int b, int e) const { return DrawnIn(m, f, repeat_, b, e); }

void SplatSpill::PlaceBySource(std::span<const std::uint16_t> multiplicity, std::span<const std::uint64_t> idStarts,
                               int threads) {
    const std::size_t buckets = start_.size() - 1;
    sources_ = int(idStarts.size()) - 1;
    const std::size_t S = std::size_t(sources_);
    std::vector<std::uint64_t> count(buckets * S, 0);  // bucket-major: k * S + s
    for (std::size_t s = 0; s < S; ++s) {
        const std::uint64_t begin = idStarts[s], end = std::min<std::uint64_t>(idStarts[s + 1], multiplicity.size());
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
        {
            std::vector<std::uint64_t> mine(buckets, 0);
#pragma omp for schedule(static) nowait
            for (std::uint64_t id = begin; id < end; ++id) {
                const int m = std::min<int>(multiplicity[std::size_t(id)], repeat_);
                if (m == 0) continue;
                const int f = int(spbr::FirstSubsetOf(seed_, id, repeat_));
                if (Drawn(m, f, share_.begin, share_.end)) ++mine[Bucket(m, f)];
            }
#pragma omp critical
            for (std::size_t k = 0; k < buckets; ++k) count[k * S + s] += mine[k];
        }
    }
    sourceStart_.assign(buckets * S, 0);
    for (std::size_t k = 0; k < buckets; ++k) {
        std::uint64_t at = start_[k];
        for (std::size_t s = 0; s < S; ++s) sourceStart_[k * S + s] = at, at += count[k * S + s];
    }
    sourceNext_ = sourceStart_;
}

Result<void> SplatSpill::AddFrom(int source, std::span<const std::uint64_t> ids, std::span<const spbr::Splat> splats,
                                 std::span<const std::uint16_t> multiplicity) {
    const std::size_t S = std::size_t(sources_);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const std::uint64_t id = ids[i];
        if (id >= multiplicity.size()) return Fail("out of core: a rank sent a point the others do not have");
        const int m = std::min<int>(multiplicity[std::size_t(id)], repeat_);
        const int f = m > 0 ? int(spbr::FirstSubsetOf(seed_, id, repeat_)) : 0;
        if (m == 0 || !Drawn(m, f, share_.begin, share_.end)) return Fail("out of core: a rank sent a point this rank does not draw");
        const std::size_t k = Bucket(m, f);
        std::uint64_t& next = sourceNext_[k * S + std::size_t(source)];
        const std::uint64_t limit = source + 1 < sources_ ? sourceStart_[k * S + std::size_t(source) + 1] : start_[k + 1];
        if (next >= limit || written_[k] >= start_[k + 1] - start_[k])
            return Fail("out of core: the input gave more points on this pass than before (was it changed while being read?)");
        memory_[std::size_t(next++)] = splats[i];
        ++written_[k];
    }
    return {};
}

std::uint64_t SplatSpill::PointsIn(int b, int e) const {
    std::uint64_t points = 0;
    for (int m = 1; m <= repeat_; ++m)
        for (int f = 0; f < repeat_; ++f)
            if (Drawn(m, f, b, e)) points += start_[Bucket(m, f) + 1] - start_[Bucket(m, f)];
    return points;
}

std::uint64_t SplatSpill::LargestBucketIn(int b, int e) const {
    std::uint64_t largest = 0;
    for (int m = 1; m <= repeat_; ++m)
        for (int f = 0; f < repeat_; ++f)
            if (Drawn(m, f, b, e)) largest = std::max(largest, start_[Bucket(m, f) + 1] - start_[Bucket(m, f)]);
    return largest;
}

Result<void> SplatSpill::Open(io::TemporaryFile file, std::uint64_t bufferBytes) {
    file_ = std::move(file);
    const std::size_t buckets = start_.size() - 1;
    std::size_t active = 0;
    for (std::size_t k = 0; k < buckets; ++k) active += start_[k + 1] > start_[k];
    // Buffers of at least 64 splats (1.75 KiB a write) and at most 1 MiB.
    pendingCapacity_ = std::clamp<std::size_t>(std::size_t(bufferBytes / sizeof(spbr::Splat) / std::max<std::size_t>(active, 1)),
                                               64, (std::size_t(1) << 20) / sizeof(spbr::Splat));
    pending_.assign(buckets, {});
    written_.assign(buckets, 0);
    return {};
}

void SplatSpill::OpenInMemory() {
    inMemory_ = true;
    memory_.resize(std::size_t(Points()));
    written_.assign(start_.size() - 1, 0);
}

Result<void> SplatSpill::Flush(std::size_t bucket) {
    std::vector<spbr::Splat>& splats = pending_[bucket];
    if (splats.empty()) return {};
    const std::uint64_t at = start_[bucket] + written_[bucket];
    if (written_[bucket] + splats.size() > start_[bucket + 1] - start_[bucket])
        return Fail("out of core: the input gave more points on this pass than before (was it changed while being read?)");
    LUCENT_TRY(file_.WriteAt(at * sizeof(spbr::Splat), BytesOf(splats)));
    written_[bucket] += splats.size();
    splats.clear();
    return {};
}

Result<void> SplatSpill::Add(const PointCloud& block, std::uint64_t firstId, std::span<const std::uint16_t> multiplicity,
                             bool colour, int threads) {
    const std::size_t n = block.Size();
    if (firstId + n > multiplicity.size())
        return Fail("out of core: the input gave more points on this pass than before (was it changed while being read?)");
    blockBucket_.resize(n), blockSplat_.resize(n);
    const bool normals = block.HasNormals();
    // The hashes and splats in parallel, the appends in id order.
#pragma omp parallel for schedule(static) num_threads(threads > 0 ? threads : omp_get_max_threads())
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t id = firstId + i;
        const int m = std::min<int>(multiplicity[id], repeat_);
        if (m == 0) {
            blockBucket_[i] = kNotDrawn;
            continue;
        }
        const int f = int(spbr::FirstSubsetOf(seed_, Key(id), repeat_));
        if (!Drawn(m, f, share_.begin, share_.end)) {
            blockBucket_[i] = kNotDrawn;
            continue;
        }
        blockBucket_[i] = std::uint32_t(Bucket(m, f));
        const float normal[3] = {normals ? block.nx[i] : 0.f, normals ? block.ny[i] : 0.f, normals ? block.nz[i] : 0.f};
        blockSplat_[i] = spbr::MakeSplat(block.x[i], block.y[i], block.z[i], colour ? block.rgba[i] : PackRgb(200, 200, 200),
                                         normals ? normal : nullptr, Key(id));
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t k = blockBucket_[i];
        if (k == kNotDrawn) continue;
        if (inMemory_) {
            if (start_[k] + written_[k] >= start_[k + 1])
                return Fail("out of core: the input gave more points on this pass than before (was it changed while being read?)");
            memory_[std::size_t(start_[k] + written_[k]++)] = blockSplat_[i];
            continue;
        }
        std::vector<spbr::Splat>& splats = pending_[k];
        if (splats.capacity() == 0) splats.reserve(pendingCapacity_);
        splats.push_back(blockSplat_[i]);
        if (splats.size() == pendingCapacity_) LUCENT_TRY(Flush(k));
    }
    return {};
}

Result<void> SplatSpill::Finish() {
    for (std::size_t k = 0; k + 1 < start_.size(); ++k) {
        if (!inMemory_) LUCENT_TRY(Flush(k));
        if (written_[k] != start_[k + 1] - start_[k])
            return Fail("out of core: the input gave fewer points on this pass than before (was it changed while being read?)");
    }
    std::vector<std::vector<spbr::Splat>>().swap(pending_);
    std::vector<std::uint32_t>().swap(blockBucket_);
    std::vector<spbr::Splat>().swap(blockSplat_);
    return {};
}

Result<spbr::SplatBuffer> SplatSpill::Load(int b, int e, const Bounds& mortonBounds, const Eigen::Vector3d& origin,
                                           bool hasNormals, int threads) {
    spbr::SplatBuffer buffer;
    buffer.origin = origin;
    buffer.repeat = repeat_;
    buffer.subsetBegin = b, buffer.subsetEnd = e;
    buffer.hasNormals = hasNormals;
    const bool moveMemory = inMemory_ && PointsIn(b, e) == Points();
    if (inMemory_ && !moveMemory) return Fail("out of core: the drawn points in memory are loaded in one group");
    if (moveMemory) buffer.splats = std::move(memory_);
    else buffer.splats.resize(std::size_t(PointsIn(b, e)));
    // Each multiplicity with points in the group is one of the buffer's groups; its
    // buckets are the file's, read in runs of consecutive drawn buckets.
    std::vector<std::size_t> bucketStart{0};  // all groups' buckets, for the sort
    std::size_t at = 0;
    for (int m = 1; m <= repeat_; ++m) {
        spbr::MultiplicityGroup group{m, std::vector<std::size_t>(std::size_t(repeat_) + 1, at)};
        for (int f = 0; f < repeat_;) {
            if (!Drawn(m, f, b, e)) {
                group.bucketStart[std::size_t(f) + 1] = at;
                ++f;
                continue;
            }
            const std::uint64_t runStart = start_[Bucket(m, f)];
            for (; f < repeat_ && Drawn(m, f, b, e); ++f) {
                at += std::size_t(start_[Bucket(m, f) + 1] - start_[Bucket(m, f)]);
                group.bucketStart[std::size_t(f) + 1] = at;
            }
            const std::size_t runPoints = std::size_t(start_[Bucket(m, f - 1) + 1] - runStart);
            const std::size_t first = at - runPoints;
            if (!moveMemory)
                LUCENT_TRY(file_.ReadAt(runStart * sizeof(spbr::Splat),
                                    std::as_writable_bytes(std::span(buffer.splats.data() + first, runPoints))));
        }
        if (group.bucketStart.back() == group.bucketStart.front()) continue;  // no point of m here
        bucketStart.insert(bucketStart.end(), group.bucketStart.begin() + 1, group.bucketStart.end());
        buffer.groups.push_back(std::move(group));
    }
    spbr::SortBucketsByMorton(buffer.splats.data(), bucketStart, spbr::MortonOfPosition(mortonBounds),
                              threads > 0 ? threads : omp_get_max_threads());
    return buffer;
}

}  // namespace lucent::pipelines
