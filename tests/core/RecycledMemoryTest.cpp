#include "lucent/core/RecycledMemory.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <sys/mman.h>

#include <gtest/gtest.h>

#include "lucent/core/LargeVector.h"

namespace lucent {
namespace {

constexpr std::size_t kMiB = std::size_t(1) << 20;

TEST(RecycledMemory, AFreedBlockServesTheNextAllocationAndOnlyTheShortfallIsNew) {
    ReleaseRecycledMemory();
    char* a = static_cast<char*>(AllocateRecycled(8 * kMiB));
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(a) % (2 * kMiB), 0u);
    std::memset(a, 7, 8 * kMiB);
    FreeRecycled(a, 8 * kMiB);
    EXPECT_EQ(RecycledBytes(), 8 * kMiB);

    // Smaller: takes 6 MiB of the kept 8, with their contents (pages moved, not new).
    char* b = static_cast<char*>(AllocateRecycled(5 * kMiB + 1));
    EXPECT_EQ(RecycledBytes(), 2 * kMiB);
    EXPECT_EQ(b[0], 7);
    EXPECT_EQ(b[6 * kMiB - 1], 7);
    // Larger than what is kept: the kept 2 MiB and new pages, all writable.
    char* c = static_cast<char*>(AllocateRecycled(10 * kMiB));
    EXPECT_EQ(RecycledBytes(), 0u);
    std::memset(c, 1, 10 * kMiB);
    std::memset(b, 2, 6 * kMiB);
    EXPECT_EQ(c[10 * kMiB - 1], 1);
    FreeRecycled(b, 5 * kMiB + 1);
    FreeRecycled(c, 10 * kMiB);
    EXPECT_EQ(RecycledBytes(), 16 * kMiB);
    ReleaseRecycledMemory();
    EXPECT_EQ(RecycledBytes(), 0u);
}

TEST(RecycledMemory, LargeVectorsReuseEachOthersPages) {
    ReleaseRecycledMemory();
    {
        LargeVector<std::uint32_t> first(3 * kMiB);  // 12 MiB
        for (std::size_t i = 0; i < first.size(); ++i) first[i] = std::uint32_t(i);
    }
    EXPECT_EQ(RecycledBytes(), 12 * kMiB);
    {
        LargeVector<std::uint64_t> second(kMiB);  // 8 MiB of the 12
        EXPECT_EQ(RecycledBytes(), 4 * kMiB);
        for (std::size_t i = 0; i < second.size(); ++i) second[i] = i * 3;
        EXPECT_EQ(second[kMiB - 1], (kMiB - 1) * 3);
        LargeVector<std::uint64_t> grown = second;  // a copy: the 4 kept and 4 new
        EXPECT_EQ(grown[kMiB - 1], (kMiB - 1) * 3);
        EXPECT_EQ(RecycledBytes(), 0u);
    }
    ReleaseRecycledMemory();
}

}  // namespace
// Fresh memory faulted in by all threads: every whole page inside the range is resident
// afterwards (mincore), its zeros kept, and the bytes at the range's ragged ends, which
// share pages with whatever lies beside it, are left alone.
TEST(RecycledMemory, PrefaultInParallelFaultsTheRangesPagesInAndChangesNothing) {
    if (std::getenv("LUCENT_NO_PREFAULT")) GTEST_SKIP() << "LUCENT_NO_PREFAULT is set";
    constexpr std::size_t kBytes = std::size_t(96) << 20, kPage = 4096;
    auto* p = static_cast<unsigned char*>(::mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0));
    ASSERT_NE(p, MAP_FAILED);
    p[0] = 0x5A, p[kBytes - 1] = 0xA5;  // their pages are resident, the rest not yet
    std::vector<unsigned char> resident(kBytes / kPage);
    ASSERT_EQ(::mincore(p, kBytes, resident.data()), 0);
    std::size_t before = 0;
    for (unsigned char r : resident) before += r & 1;
    EXPECT_LT(before, resident.size() / 2);
    PrefaultInParallel(p + 1, kBytes - 2);
    ASSERT_EQ(::mincore(p, kBytes, resident.data()), 0);
    for (std::size_t page = 1; page + 1 < resident.size(); ++page) ASSERT_TRUE(resident[page] & 1) << "page " << page;
    EXPECT_EQ(p[0], 0x5A);
    EXPECT_EQ(p[kBytes - 1], 0xA5);
    for (std::size_t at = 1; at + 1 < kBytes; at += 65521) ASSERT_EQ(p[at], 0) << at;
    ::munmap(p, kBytes);
}

}  // namespace lucent
