#pragma once
// An allocator for large per-point and per-pixel arrays: allocations of 4 MiB and more
// are aligned to 2 MiB and marked MADV_HUGEPAGE (Linux), which cuts page faults by 512x
// (on this project's VMs a first-touch fault per 4 KiB page cost more than the work on
// the data), and come from RecycledMemory, which keeps the pages of freed blocks for the
// next ones; and resize leaves new elements uninitialised, so use it only for arrays
// written in full before they are read (assign(n, v) still fills).
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>
#include <vector>

#include "lucent/core/RecycledMemory.h"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lucent {

template <class T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr std::size_t kHugePage = std::size_t(2) << 20;
    static constexpr std::size_t kThreshold = std::size_t(4) << 20;

    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) {}

    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < kThreshold) return static_cast<T*>(::operator new(bytes));
        return static_cast<T*>(AllocateRecycled(bytes));  // huge pages, and pages already touched
    }
    void deallocate(T* p, std::size_t n) {
        if (n * sizeof(T) < kThreshold) ::operator delete(p);
        else FreeRecycled(p, n * sizeof(T));
    }
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;  // default-initialise: no zeroing pass
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const { return true; }
};

template <class T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace lucent
