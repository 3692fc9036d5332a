#include "lucent/spbr/SplatBuffer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include <omp.h>

#include "lucent/core/Check.h"
#include "lucent/core/Morton.h"
#include "lucent/core/RadixSort.h"
#include "lucent/core/Random.h"
#include "lucent/spbr/SplatRules.h"

namespace lucent::spbr {
namespace {

std::int16_t ToSnorm16(float v) {
    return std::int16_t(std::lround(std::clamp(v, -1.f, 1.f) * 32767.f));
}

// A bucket this small is always sorted on its own (its scratch is at most 1.5 MiB per thread).
constexpr std::size_t kSmallBucket = std::size_t(1) << 16;

}  // namespace

std::size_t SplatBuffer::DrawCount() const {
    std::size_t draws = 0;
    for (int j = subsetBegin; j < subsetEnd; ++j) ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) { draws += e - b; });
    return draws;
}

std::uint32_t FirstSubsetOf(std::uint64_t seed, std::uint64_t globalId, int repeat) {
    return UniformBelow(HashIndex(seed, globalId, 1), std::uint32_t(repeat));
}

Splat MakeSplat(float x, float y, float z, std::uint32_t rgba, const float* normal, std::uint64_t globalId) {
    Splat s;
    s.x = x, s.y = y, s.z = z;
    s.rgba = rgba;
    if (normal) {
        s.n[0] = ToSnorm16(normal[0]), s.n[1] = ToSnorm16(normal[1]), s.n[2] = ToSnorm16(normal[2]);
    } else {
        s.n[0] = s.n[1] = s.n[2] = 0;
    }
    s.unused = 0;
    s.drawKey = PointDrawKey(globalId);
    return s;
}

void SortBucketsByMorton(Splat* splats, std::span<const std::size_t> bucketStart, const MortonOfPosition& morton,
                         int threads) {
    std::size_t largestBucket = 0;
    for (std::size_t b = 0; b + 1 < bucketStart.size(); ++b)
        largestBucket = std::max(largestBucket, bucketStart[b + 1] - bucketStart[b]);
    std::vector<LargeVector<std::uint64_t>> keys(static_cast<std::size_t>(threads));
    std::vector<LargeVector<std::uint32_t>> order(static_cast<std::size_t>(threads));
    std::vector<LargeVector<Splat>> sorted(static_cast<std::size_t>(threads));
    for (int t = 0; t < threads; ++t) {
        keys[std::size_t(t)].resize(2 * largestBucket), order[std::size_t(t)].resize(2 * largestBucket);
        sorted[std::size_t(t)].resize(largestBucket);
    }
    const std::size_t buckets = bucketStart.empty() ? 0 : bucketStart.size() - 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::size_t b = 0; b < buckets; ++b) {
        const std::size_t first = bucketStart[b], count = bucketStart[b + 1] - first;
        if (count < 2) continue;
        const std::size_t t = std::size_t(omp_get_thread_num());
        std::uint64_t* key = keys[t].data();
        std::uint32_t* index = order[t].data();
        Splat* bucket = splats + first;
        for (std::size_t k = 0; k < count; ++k) key[k] = morton(bucket[k].x, bucket[k].y, bucket[k].z), index[k] = std::uint32_t(k);
        if (RadixSortPairsSerial(key, index, key + largestBucket, index + largestBucket, count, MortonOfPosition::kBits))
            index += largestBucket;
        // Gathered into scratch and copied back: independent reads, where following
        // the permutation's cycles in place waited on each read in turn.
        Splat* out = sorted[t].data();
        for (std::size_t k = 0; k < count; ++k) out[k] = bucket[index[k]];
        std::copy_n(out, count, bucket);
    }
}

SplatBuffer BuildSplatBuffer(const PointCloud& cloud, std::span<const std::uint16_t> multiplicity, int repeat,
                             std::uint64_t seed, const ProgressFn& progress, const SplatBufferPart& part,
                             const CancelToken* cancel) {
    LUCENT_CHECK(repeat >= 1);
    LUCENT_CHECK(multiplicity.empty() || multiplicity.size() == cloud.Size());
    LUCENT_CHECK(part.ids.empty() || part.ids.size() == cloud.Size());
    LUCENT_CHECK(cloud.Size() < std::numeric_limits<std::uint32_t>::max());
    const std::size_t n = cloud.Size();
    const std::size_t lr = std::size_t(repeat);
    const int subsetBegin = part.subsetEnd > 0 ? std::clamp(part.subsetBegin, 0, repeat) : 0;
    const int subsetEnd = part.subsetEnd > 0 ? std::clamp(part.subsetEnd, subsetBegin, repeat) : repeat;
    auto idOf = [&](std::size_t i) { return part.ids.empty() ? part.firstId + i : part.ids[i]; };
    auto firstSubsetOf = [&](std::size_t i) { return FirstSubsetOf(seed, idOf(i), repeat); };
    // A point is stored if it is drawn in a subset of [subsetBegin, subsetEnd): its
    // subsets f .. f + m - 1 (mod L_R) start inside the range, or reach its start.
    const bool allSubsets = subsetBegin == 0 && subsetEnd == repeat;
    auto multiplicityOf = [&](std::size_t i) -> int {
        const int m = multiplicity.empty() ? 1 : std::min<int>(multiplicity[i], repeat);
        if (allSubsets || m == 0) return m;
        const int f = int(firstSubsetOf(i));
        const bool drawn = (f >= subsetBegin && f < subsetEnd) || (subsetBegin - f + repeat) % repeat < m;
        return drawn ? m : 0;
    };

    // Checked between the passes below: a cancelled build returns an empty buffer.
    const auto cancelled = [&] { return IsCancelled(cancel); };
    if (cancelled()) return SplatBuffer{};

    SplatBuffer buffer;
    buffer.origin = cloud.origin;
    buffer.repeat = repeat;
    buffer.subsetBegin = subsetBegin, buffer.subsetEnd = subsetEnd;
    buffer.hasNormals = cloud.HasNormals();

    // Every pass over the points below works on the same slices, one slice per loop
    // iteration (so every slice is done even if OpenMP gives fewer threads), and the
    // order they produce does not depend on the thread count.
    const int threads = omp_get_max_threads();
    auto sliceOf = [&](int t) { return std::pair{n * std::size_t(t) / std::size_t(threads), n * std::size_t(t + 1) / std::size_t(threads)}; };

    // One group per multiplicity present (usually just m = 1). The per-slice counts are
    // allocated before each region, so nothing in it can throw.
    std::vector<std::vector<std::size_t>> perThread(static_cast<std::size_t>(threads));
    for (auto& counts : perThread) counts.assign(lr + 1, 0);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
        auto& counts = perThread[std::size_t(t)];
        const auto [begin, end] = sliceOf(t);
        for (std::size_t i = begin; i < end; ++i) ++counts[std::size_t(multiplicityOf(i))];
    }
    std::vector<std::size_t> pointsWithMultiplicity(lr + 1, 0);
    for (const auto& counts : perThread)
        for (std::size_t m = 0; m <= lr; ++m) pointsWithMultiplicity[m] += counts[m];
    std::vector<int> groupOfMultiplicity(lr + 1, -1);
    for (std::size_t m = 1; m <= lr; ++m) {
        if (!pointsWithMultiplicity[m]) continue;
        groupOfMultiplicity[m] = int(buffer.groups.size());
        buffer.groups.push_back({int(m), {}});
    }
    if (cancelled()) return SplatBuffer{};
    ReportProgress(progress, "ordering points", 0.1);

    // Counting sort by bucket (group, first subset); stable, so deterministic. Bucket
    // bucketCount = not drawn (m = 0).
    const std::size_t bucketCount = buffer.groups.size() * lr;
    auto bucketOf = [&](std::size_t i) -> std::size_t {
        const int g = groupOfMultiplicity[std::size_t(multiplicityOf(i))];
        return g < 0 ? bucketCount : std::size_t(g) * lr + firstSubsetOf(i);
    };
    // The bucket is computed again where it is needed rather than kept: a hash per point
    // costs less than 4 bytes per point of memory at the peak (fresh pages, first touch).
    for (auto& counts : perThread) counts.assign(bucketCount + 1, 0);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
        auto& counts = perThread[std::size_t(t)];
        const auto [begin, end] = sliceOf(t);
        for (std::size_t i = begin; i < end; ++i) ++counts[bucketOf(i)];
    }
    std::vector<std::size_t> bucketStart(bucketCount + 1, 0);
    for (const auto& counts : perThread)
        for (std::size_t b = 0; b < bucketCount; ++b) bucketStart[b + 1] += counts[b];
    for (std::size_t b = 0; b < bucketCount; ++b) bucketStart[b + 1] += bucketStart[b];
    const std::size_t stored = bucketStart[bucketCount];
    if (cancelled()) return SplatBuffer{};
    ReportProgress(progress, "ordering points", 0.3);

    // Sorted by (bucket, Morton code of the position, input order): nearby points, nearby
    // pixels, warm cache lines. The Morton code has 16 bits per axis in a box all parts
    // of a cloud share, so the order never depends on which points a part holds.
    const MortonOfPosition morton(part.mortonBounds ? *part.mortonBounds : ComputeBounds(cloud));
    const bool colour = cloud.HasColour() || !part.rgba.empty(), normals = cloud.HasNormals();
    const std::span<const std::uint32_t> rgba = part.rgba.empty() ? std::span<const std::uint32_t>(cloud.rgba) : part.rgba;
    LUCENT_CHECK(rgba.empty() || rgba.size() == n);
    auto splatOf = [&](std::size_t i) {
        const float normal[3] = {normals ? cloud.nx[i] : 0.f, normals ? cloud.ny[i] : 0.f, normals ? cloud.nz[i] : 0.f};
        return MakeSplat(cloud.x[i], cloud.y[i], cloud.z[i], colour ? rgba[i] : PackRgb(255, 255, 255),
                         normals ? normal : nullptr, idOf(i));
    };
    std::size_t largestBucket = 0;
    for (std::size_t b = 0; b < bucketCount; ++b) largestBucket = std::max(largestBucket, bucketStart[b + 1] - bucketStart[b]);
    // Per bucket, each thread sorts in its own scratch of 52 bytes per point of the largest
    // bucket; allowed up to 4 bytes per stored point in all (so the peak stays below that
    // of the splats plus a 4-byte bucket per point, the global sort's), else one sort of
    // every stored point.
    const std::size_t scratchPerPoint = 2 * sizeof(std::uint64_t) + 2 * sizeof(std::uint32_t) + sizeof(Splat);
    const bool perBucket = largestBucket <= kSmallBucket ||
                           largestBucket * scratchPerPoint * std::size_t(threads) <= 4 * stored;
    buffer.splats.resize(stored);
    if (perBucket) {
        // Written bucket by bucket in input order (each slice after the slices before it):
        // the writes go to one stream per bucket, not one random place per point.
        std::vector<std::size_t> next(bucketStart.begin(), bucketStart.end() - 1);
        for (auto& counts : perThread)  // each slice's count becomes its first place
            for (std::size_t b = 0; b < bucketCount; ++b) {
                const std::size_t k = counts[b];
                counts[b] = next[b];
                next[b] += k;
            }
#pragma omp parallel for schedule(static, 1) num_threads(threads)
        for (int t = 0; t < threads; ++t) {
            auto& at = perThread[std::size_t(t)];
            const auto [begin, end] = sliceOf(t);
            for (std::size_t i = begin; i < end; ++i) {
                const std::size_t b = bucketOf(i);
                if (b == bucketCount) continue;
                buffer.splats[at[b]++] = splatOf(i);
            }
        }
        if (cancelled()) return SplatBuffer{};
        ReportProgress(progress, "ordering points", 0.6);
        // Each bucket sorted by Morton code, stably (its points are in input order).
        SortBucketsByMorton(buffer.splats.data(), bucketStart, morton, threads);
    } else {
        // One bucket holds much of the buffer (few subsets): one parallel sort of every
        // stored point by (bucket, Morton code), then a scatter in input order.
        const int bucketBits = std::max(1, int(std::bit_width(bucketCount)));
        // One key when the bucket fits above the Morton code's 48 bits; otherwise the Morton
        // code first and the bucket second (LSD order: the same result).
        const bool oneKey = bucketBits <= 64 - MortonOfPosition::kBits;
        // The stored points in input order (each thread's slice after the slices before it).
        std::vector<std::size_t> storedBefore(std::size_t(threads) + 1, 0);
        for (int t = 0; t < threads; ++t)
            storedBefore[std::size_t(t) + 1] = storedBefore[std::size_t(t)] + (sliceOf(t).second - sliceOf(t).first) -
                                               perThread[std::size_t(t)][bucketCount];
        LargeVector<std::uint64_t> keys(stored);
        LargeVector<std::uint32_t> order(stored);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
        for (int t = 0; t < threads; ++t) {
            const auto [begin, end] = sliceOf(t);
            std::size_t k = storedBefore[std::size_t(t)];
            for (std::size_t i = begin; i < end; ++i) {
                const std::size_t b = bucketOf(i);
                if (b == bucketCount) continue;
                order[k] = std::uint32_t(i);
                keys[k] = (oneKey ? std::uint64_t(b) << MortonOfPosition::kBits : 0) |
                          morton(cloud.x[i], cloud.y[i], cloud.z[i]);
                ++k;
            }
        }
        if (cancelled()) return SplatBuffer{};
        RadixSortPairs(keys, order, oneKey ? bucketBits + MortonOfPosition::kBits : MortonOfPosition::kBits, threads);
        if (!oneKey) {
            if (cancelled()) return SplatBuffer{};
#pragma omp parallel for schedule(static) num_threads(threads)
            for (std::size_t k = 0; k < stored; ++k) keys[k] = bucketOf(order[k]);
            RadixSortPairs(keys, order, bucketBits, threads);
        }
        LargeVector<std::uint64_t>().swap(keys);
        if (cancelled()) return SplatBuffer{};
        ReportProgress(progress, "ordering points", 0.8);

        // Each input point's place in the buffer (kNotInOrder for m = 0), so the splats are
        // written by scattering in input order: gathering in buffer order cost a random read
        // per column (7 per point: 18 s instead of a few at 100M points).
        const LargeVector<std::uint32_t> slot = InverseOrder(order, n, threads);
        LargeVector<std::uint32_t>().swap(order);
        if (cancelled()) return SplatBuffer{};
        ReportProgress(progress, "ordering points", 0.9);
#pragma omp parallel for schedule(static) num_threads(threads)
        for (std::size_t i = 0; i < n; ++i)
            if (slot[i] != kNotInOrder) buffer.splats[slot[i]] = splatOf(i);
    }
    for (std::size_t g = 0; g < buffer.groups.size(); ++g)
        buffer.groups[g].bucketStart.assign(bucketStart.begin() + std::ptrdiff_t(g * lr),
                                            bucketStart.begin() + std::ptrdiff_t((g + 1) * lr + 1));
    ReportProgress(progress, "ordering points", 1.0);
    return buffer;
}

}  // namespace lucent::spbr
