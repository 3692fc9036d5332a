#pragma once
// The processes one job is split across, as the pipelines see them: MPI ranks in the
// CLI (apps/lucent/MpiRanks.cpp implements this over MPI; the library itself has no MPI
// in it), or this process alone (OneRank). Every call is collective: each rank makes
// the same calls in the same order, and a rank that failed says so through Agree first,
// so that no rank waits in a call another will never make.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include "lucent/core/Result.h"

namespace lucent::pipelines {

class RankGroup {
public:
    virtual ~RankGroup() = default;
    virtual int Rank() const = 0;
    virtual int Count() const = 0;
    // Every rank gets the outcome of the lowest failing rank ("rank K: ..." when not all failed).
    virtual Result<void> Agree(const Result<void>& local) const = 0;
    // Element by element over the ranks, the result on every rank.
    virtual void SumAll(std::span<std::uint64_t> values) const = 0;
    virtual void MaxAll(std::span<float> values) const = 0;
    // Every rank's bytes, one after the other in rank order, on every rank.
    virtual std::vector<std::byte> GatherAll(std::span<const std::byte> mine) const = 0;
    // `root`'s bytes into every rank's `bytes` (the same size on each).
    virtual void Broadcast(std::span<std::byte> bytes, int root) const = 0;
    // toEach[d] goes to rank d; returns what each rank sent this one, by source rank.
    // Each message must stay below 2 GiB.
    virtual std::vector<std::vector<std::byte>> AllToAll(const std::vector<std::vector<std::byte>>& toEach) const = 0;
};

// This process alone: rank 0 of 1, every call a no-op or a copy.
class OneRank final : public RankGroup {
public:
    int Rank() const override { return 0; }
    int Count() const override { return 1; }
    Result<void> Agree(const Result<void>& local) const override { return local; }
    void SumAll(std::span<std::uint64_t>) const override {}
    void MaxAll(std::span<float>) const override {}
    std::vector<std::byte> GatherAll(std::span<const std::byte> mine) const override {
        return {mine.begin(), mine.end()};
    }
    void Broadcast(std::span<std::byte>, int) const override {}
    std::vector<std::vector<std::byte>> AllToAll(const std::vector<std::vector<std::byte>>& toEach) const override {
        return toEach;
    }
};

// GatherAll of plain values: every rank's `mine`, in rank order.
template <class T>
std::vector<T> GatherAllOf(const RankGroup& ranks, std::span<const T> mine) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::vector<std::byte> bytes = ranks.GatherAll(std::as_bytes(mine));
    std::vector<T> all(bytes.size() / sizeof(T));
    if (!all.empty()) std::memcpy(all.data(), bytes.data(), all.size() * sizeof(T));
    return all;
}

}  // namespace lucent::pipelines
