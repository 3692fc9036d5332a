#pragma once
// Sorting large arrays of 64-bit keys with 32-bit payloads (point indices), as the
// voxel grid and the renderer's splat order both need: linear time, and stable, so equal
// keys keep their input order and results do not depend on the thread count. And the
// inverse of such an order, for writing sorted data by scattering in input order.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <omp.h>

#include "lucent/core/LargeVector.h"

namespace lucent {

// Stable parallel LSD radix sort of (key, value) pairs by the low keyBits of key, 11
// bits per pass. Passes where every key has the same digit are skipped.
template <class Keys, class Values>
void RadixSortPairs(Keys& keys, Values& values, int keyBits, int threads) {
    constexpr int kDigitBits = 11;
    constexpr std::size_t kBuckets = std::size_t(1) << kDigitBits;
    const std::size_t n = keys.size();
    std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>> keysOut(n);
    std::vector<std::uint32_t, HugePageAllocator<std::uint32_t>> valuesOut(n);
    std::vector<std::size_t> offsets(std::size_t(threads) * kBuckets);
    for (int shift = 0; shift < keyBits; shift += kDigitBits) {
        bool skip = false;
#pragma omp parallel num_threads(threads)
        {
            const std::size_t t = std::size_t(omp_get_thread_num());
            const std::size_t teamSize = std::size_t(omp_get_num_threads());
            const std::size_t begin = n * t / teamSize, end = n * (t + 1) / teamSize;
            std::size_t* count = &offsets[t * kBuckets];
            std::fill(count, count + kBuckets, 0);
            for (std::size_t i = begin; i < end; ++i) ++count[(keys[i] >> shift) & (kBuckets - 1)];
#pragma omp barrier
#pragma omp single
            {
                std::size_t offset = 0;
                for (std::size_t b = 0; b < kBuckets; ++b)
                    for (std::size_t tt = 0; tt < teamSize; ++tt) {
                        const std::size_t c = offsets[tt * kBuckets + b];
                        if (c == n) skip = true;  // one digit value for all keys
                        offsets[tt * kBuckets + b] = offset;
                        offset += c;
                    }
            }
            if (!skip)
                for (std::size_t i = begin; i < end; ++i) {
                    const std::size_t pos = count[(keys[i] >> shift) & (kBuckets - 1)]++;
                    keysOut[pos] = keys[i];
                    valuesOut[pos] = values[i];
                }
        }
        if (!skip) keys.swap(keysOut), values.swap(valuesOut);
    }
}


// The same on one thread, for runs that fit in cache (e.g. one bucket of a larger sort):
// a stable LSD radix sort of the n pairs (keys[i], values[i]) by the low keyBits of the
// keys, 12 bits per pass, ping-ponging with the caller's scratch of n each. Returns
// whether the sorted pairs ended in the scratch (true) or in place (false).
inline bool RadixSortPairsSerial(std::uint64_t* keys, std::uint32_t* values, std::uint64_t* keysScratch,
                                 std::uint32_t* valuesScratch, std::size_t n, int keyBits) {
    constexpr int kDigitBits = 12;
    constexpr std::size_t kBuckets = std::size_t(1) << kDigitBits;
    constexpr int kMaxPasses = (64 + kDigitBits - 1) / kDigitBits;
    const int passes = std::min(kMaxPasses, (keyBits + kDigitBits - 1) / kDigitBits);
    std::vector<std::uint32_t> count(std::size_t(passes) * kBuckets, 0);  // every digit's histogram, one read
    for (std::size_t i = 0; i < n; ++i)
        for (int p = 0; p < passes; ++p) ++count[std::size_t(p) * kBuckets + ((keys[i] >> (p * kDigitBits)) & (kBuckets - 1))];
    bool inScratch = false;
    for (int p = 0; p < passes; ++p) {
        std::uint32_t* c = &count[std::size_t(p) * kBuckets];
        const int shift = p * kDigitBits;
        if (n == 0 || c[(keys[0] >> shift) & (kBuckets - 1)] == n) continue;  // one digit value for all keys
        std::uint32_t offset = 0;
        for (std::size_t b = 0; b < kBuckets; ++b) {
            const std::uint32_t k = c[b];
            c[b] = offset;
            offset += k;
        }
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint32_t at = c[(keys[i] >> shift) & (kBuckets - 1)]++;
            keysScratch[at] = keys[i];
            valuesScratch[at] = values[i];
        }
        std::swap(keys, keysScratch), std::swap(values, valuesScratch);
        inScratch = !inScratch;
    }
    return inScratch;
}

constexpr std::uint32_t kNotInOrder = std::numeric_limits<std::uint32_t>::max();

// The place of each of n inputs in `order` (order[place] = input), kNotInOrder for the
// inputs `order` leaves out. Writing sorted data by scattering in input order reads the
// inputs front to back at one random write each, where gathering in sorted order costs
// a random read per input column.
template <class Order>
LargeVector<std::uint32_t> InverseOrder(const Order& order, std::size_t n, int threads) {
    LargeVector<std::uint32_t> place(n);
    if (order.size() < n) std::fill(place.begin(), place.end(), kNotInOrder);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t k = 0; k < order.size(); ++k) place[order[k]] = std::uint32_t(k);
    return place;
}

}  // namespace lucent
