#include "lucent/core/RecycledMemory.h"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <omp.h>
#include <mutex>
#include <new>
#include <unordered_map>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lucent {
namespace {

constexpr std::size_t kHugePage = std::size_t(2) << 20;

std::size_t RoundUp(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

#if defined(__linux__)

// A range of pages inside one mapping (mremap moves ranges within one mapping only).
struct Piece {
    char* at;
    std::size_t bytes;
};

struct Recycler {
    std::mutex mutex;
    std::vector<Piece> kept;
    std::size_t keptBytes = 0;
    std::unordered_map<void*, std::vector<Piece>> pieces;  // of each live block
};

Recycler& TheRecycler() {
    static Recycler* recycler = new Recycler;  // never destroyed: blocks may be freed at exit
    return *recycler;
}

// Below this, faulting in parallel gains less than starting the threads costs.
constexpr std::size_t kPrefaultFrom = std::size_t(64) << 20;

}  // namespace

void PrefaultInParallel(void* at, std::size_t bytes) {
    static const bool enabled = !std::getenv("LUCENT_NO_PREFAULT");
    if (!enabled || bytes < kPrefaultFrom || omp_in_parallel()) return;
    // Only whole pages inside the range: the partial ones at its ends may be another
    // object's.
    constexpr std::uintptr_t kPage = 4096;
    const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(at) + kPage - 1) & ~(kPage - 1);
    const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(at) + bytes) & ~(kPage - 1);
    if (end <= begin) return;
    const auto chunks = std::int64_t((end - begin + kHugePage - 1) / kHugePage);
#pragma omp parallel for schedule(dynamic, 8)
    for (std::int64_t i = 0; i < chunks; ++i) {
        char* chunk = reinterpret_cast<char*>(begin + std::uintptr_t(i) * kHugePage);
        const std::size_t length = std::min<std::size_t>(kHugePage, end - reinterpret_cast<std::uintptr_t>(chunk));
#if defined(MADV_POPULATE_WRITE)
        if (::madvise(chunk, length, MADV_POPULATE_WRITE) == 0) continue;
#endif
        // Older kernels: a write to each page (fresh pages read 0, so 0 changes nothing).
        for (std::size_t b = 0; b < length; b += kPage) *static_cast<volatile char*>(chunk + b) = 0;
    }
}

namespace {

// An inaccessible 2 MiB-aligned range of `bytes`, to fill.
char* Reserve(std::size_t bytes) {
    void* raw = ::mmap(nullptr, bytes + kHugePage, PROT_NONE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    char* base = static_cast<char*>(raw);
    char* aligned = reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(base) + kHugePage - 1) / kHugePage * kHugePage);
    if (aligned > base) ::munmap(base, std::size_t(aligned - base));
    char* end = aligned + bytes;
    if (end < base + bytes + kHugePage) ::munmap(end, std::size_t(base + bytes + kHugePage - end));
    return aligned;
}

#endif

}  // namespace

#if defined(__linux__)

void* AllocateRecycled(std::size_t bytes) {
    const std::size_t size = RoundUp(bytes);
    char* block = Reserve(size);
    std::vector<Piece> parts;
    std::size_t filled = 0;
    Recycler& r = TheRecycler();
    {
        std::lock_guard lock(r.mutex);
        while (filled < size && !r.kept.empty()) {
            Piece& piece = r.kept.back();
            const std::size_t take = std::min(piece.bytes, size - filled);
            void* moved = ::mremap(piece.at, take, take, MREMAP_MAYMOVE | MREMAP_FIXED, block + filled);
            if (moved == MAP_FAILED) {  // not expected; give the piece back to the system
                ::munmap(piece.at, piece.bytes);
                r.keptBytes -= piece.bytes;
                r.kept.pop_back();
                continue;
            }
            parts.push_back({block + filled, take});
            filled += take, r.keptBytes -= take;
            if (take == piece.bytes) r.kept.pop_back();
            else piece.at += take, piece.bytes -= take;
        }
    }
    if (filled < size) {
        void* fresh = ::mmap(block + filled, size - filled, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_FIXED, -1, 0);
        if (fresh == MAP_FAILED) {
            for (const Piece& p : parts) FreeRecycled(p.at, p.bytes);  // keep what was moved
            ::munmap(block + filled, size - filled);
            throw std::bad_alloc();
        }
        parts.push_back({block + filled, size - filled});
    }
#if defined(MADV_HUGEPAGE)
    ::madvise(block, size, MADV_HUGEPAGE);  // advice only: failure changes nothing
#endif
    PrefaultInParallel(block + filled, size - filled);
    std::lock_guard lock(r.mutex);
    r.pieces[block] = std::move(parts);
    return block;
}

void FreeRecycled(void* block, std::size_t bytes) {
    if (!block) return;
    Recycler& r = TheRecycler();
    std::lock_guard lock(r.mutex);
    const auto it = r.pieces.find(block);
    if (it == r.pieces.end()) {  // a piece given back by a failed allocation
        r.kept.push_back({static_cast<char*>(block), RoundUp(bytes)});
        r.keptBytes += RoundUp(bytes);
        return;
    }
    for (const Piece& p : it->second) r.kept.push_back(p), r.keptBytes += p.bytes;
    r.pieces.erase(it);
}

void ReleaseRecycledMemory() {
    Recycler& r = TheRecycler();
    std::lock_guard lock(r.mutex);
    for (const Piece& p : r.kept) ::munmap(p.at, p.bytes);
    r.kept.clear();
    r.keptBytes = 0;
}

std::size_t RecycledBytes() {
    Recycler& r = TheRecycler();
    std::lock_guard lock(r.mutex);
    return r.keptBytes;
}

#else  // elsewhere: plain aligned allocations

void* AllocateRecycled(std::size_t bytes) {
    void* p = std::aligned_alloc(kHugePage, RoundUp(bytes));
    if (!p) throw std::bad_alloc();
    return p;
}
void FreeRecycled(void* block, std::size_t) { std::free(block); }
void ReleaseRecycledMemory() {}
std::size_t RecycledBytes() { return 0; }

#endif

}  // namespace lucent
