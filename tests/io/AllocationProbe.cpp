#include "AllocationProbe.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace lucent::io::test {
namespace {
std::atomic<std::size_t> largest{0};
}

void ResetLargestAllocation() { largest.store(0); }
std::size_t LargestAllocation() { return largest.load(); }

}  // namespace lucent::io::test

void* operator new(std::size_t size) {
    std::size_t seen = lucent::io::test::largest.load(std::memory_order_relaxed);
    while (size > seen && !lucent::io::test::largest.compare_exchange_weak(seen, size)) {
    }
    if (void* p = std::malloc(size ? size : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
