#pragma once
// The ceiling of the CPU pass: the least work that draws the same list of draws as the
// real L_R-subset pass. Every draw of every subset (a point of multiplicity m is drawn m
// times, in buffer order, which is Morton order within each subset's buckets) is
// projected to one pixel and min-stored as one branch-free 64-bit key, depth bits above
// colour, into a screen-sized buffer per thread; no splat sizes, no shading, no per-subset
// depth buffers, no accumulation. The real pass does all of that on top, so
// real / ceiling says how far the pass is from what the hardware does on the simplest
// version of its work.
#include <cstdint>
#include <vector>

#include "lucent/spbr/FrameSettings.h"
#include "lucent/spbr/SplatBuffer.h"

namespace lucent::bench {

class CeilingPass {
public:
    // Runs the pass on `threads` threads; returns a checksum of the merged buffer (so the
    // work cannot be optimised away). Draws() is the number of draws it made.
    std::uint64_t Run(const spbr::SplatBuffer& buffer, const spbr::FrameSettings& frame, int threads);
    std::size_t Draws() const { return draws_; }

private:
    std::vector<std::vector<std::uint64_t>> screens_;  // one per thread, W * H + 1 (the last: off screen)
    std::size_t draws_ = 0;
};

}  // namespace lucent::bench
