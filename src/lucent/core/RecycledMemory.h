#pragma once
// Large blocks (LargeVector's allocations of 4 MiB and more) that keep their pages when
// freed, for the next large allocation of the process.
//
// Why: on this project's VMs the first touch of memory new to the process costs far more
// than the work on it (2 GiB took 11 s of page faults, 0.2 GB/s, where writing it again
// took 0.3 s), and a preparation allocates and frees several arrays of 4 to 28 bytes per
// point in turn (sort keys and scratch, grid columns, the splat buffer). A freed block is
// kept mapped; an allocation is assembled from kept blocks by moving their pages into one
// new 2 MiB-aligned range (mremap: no copy, no fault), and only what they lack is new.
//
// Peak memory: an allocation takes every kept block before it maps anything new, so the
// process holds at most its peak of live memory, as without recycling; but it keeps that
// until ReleaseRecycledMemory (PrepareRender calls it when it is done).
//
// Contents of a block are unspecified (old data), like LargeVector's uninitialised resize.
#include <cstddef>

namespace lucent {

// A block of at least `bytes` (rounded up to 2 MiB), 2 MiB-aligned, marked for huge pages.
// Throws std::bad_alloc when the system has no memory for it.
void* AllocateRecycled(std::size_t bytes);
// Keeps the block (from AllocateRecycled, with the same `bytes`) for later allocations.
void FreeRecycled(void* block, std::size_t bytes);
// Returns the kept blocks to the system.
void ReleaseRecycledMemory();
// Bytes kept now (for tests and reports).
std::size_t RecycledBytes();

// Faults the whole pages of [at, at + bytes) in with every OpenMP thread at once (64 MiB
// and more, outside a parallel region), for fresh memory that a serial loop would touch
// first (a resize, a scatter, a sort pass). Here the host provides memory on first touch
// (the balloon driver hands freed pages back within seconds): a fresh 2 GiB took 0.44-0.58
// GB/s from one thread, 0.86-1.06 GB/s from two. LUCENT_NO_PREFAULT=1 turns it off (to
// measure). Fresh memory keeps its zeros (kernels without MADV_POPULATE_WRITE get a zero
// written to each page).
void PrefaultInParallel(void* at, std::size_t bytes);

}  // namespace lucent
