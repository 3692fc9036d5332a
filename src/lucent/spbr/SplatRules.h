#pragma once
// The rules of the SPBR model that every back end (the CPU rasterizer, the GL shaders,
// picking) must apply identically, written once:
//   - the splat side: a point whose ideal side is a pixels (sqrt(s) over the pixel
//     footprint at its depth) is drawn as a k x k square with k = floor(a) or
//     floor(a) + 1, the larger with probability pHigh, so that E[k^2] = a^2; at or past
//     the cap, the cap;
//   - where its square starts, from its centre in pixels;
//   - the random draw of k in a subset;
//   - the resolve: the average over the subsets drawn, the background where a subset
//     left a pixel uncovered.
// The GLSL in render_gpu/shaders/SplatShaders.h restates these lines in GLSL; keep them
// in step.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "lucent/core/Random.h"

namespace lucent::spbr {

constexpr float kColourScale = 65535.f;  // shaded colour as 16-bit fixed point in the CPU sums

// The side k of a splat is `side`, or side + 1 with probability pHigh.
struct SplatSide {
    float side;   // floor(a), or the cap
    float pHigh;  // (a^2 - side^2) / (2 side + 1); 0 at the cap
};

[[gnu::always_inline]] inline SplatSide SplatSideFor(float a, float maxSplat) {
    const bool capped = a >= maxSplat;
    const float side = capped ? maxSplat : std::floor(std::min(a, maxSplat));
    return {side, capped ? 0.f : (a * a - side * side) / (2.f * side + 1.f)};
}

// The first pixel column (or row) of a square of `side` pixels centred at `centre`.
[[gnu::always_inline]] inline float SquareStart(float centre, float side) {
    return std::floor(centre - 0.5f * side + 0.5f);
}

// A point's 32-bit draw key, a function of its global id only (so the same point draws
// the same sizes whichever part of a cloud it is rendered in). Stored with the splat.
constexpr std::uint32_t PointDrawKey(std::uint64_t globalId) { return std::uint32_t(Mix64(globalId) >> 32); }

// lowbias32 (Wellons): the 32-bit mix the GLSL can run too.
constexpr std::uint32_t Mix32(std::uint32_t x) {
    x ^= x >> 16, x *= 0x7feb352du, x ^= x >> 15, x *= 0x846ca68bu, x ^= x >> 16;
    return x;
}

// The uniform in [0, 1) that decides whether a splat is drawn at side + 1 in `subset`:
// larger = draw(pointKey) < pHigh. 32-bit arithmetic only, the same bits on the CPU and
// in the vertex shader; the per-subset key is computed once per subset.
class SplatSizeDraw {
public:
    SplatSizeDraw(std::uint64_t seed, int subset)
        : key_(Mix32(std::uint32_t(seed ^ (seed >> 32)) ^ ((std::uint32_t(subset) + 2u) * 0x9E3779B9u))) {}
    float operator()(std::uint32_t pointKey) const {
        // Through int32 (the same value: 24 bits) so that loops of draws vectorise.
        return float(std::int32_t(Mix32(key_ + pointKey * 0x85EBCA6Bu) >> 8)) * (1.f / 16777216.f);
    }
    std::uint32_t SubsetKey() const { return key_; }  // the GL renderer's uniform

private:
    std::uint32_t key_;
};

// The side drawn for a splat in a subset, given the draw.
[[gnu::always_inline]] inline int DrawnSide(const SplatSide& s, float draw) {
    return int(s.side) + (draw < s.pHigh ? 1 : 0);
}

// One channel of the resolved image: the sum of the colours the subsets showed at the
// pixel, plus the background for each subset that left it uncovered, over the subsets
// drawn (the background alone before any subset).
template <class T>
T ResolveChannel(T colourSum, T covered, int subsetsDone, T background) {
    const T uncovered = subsetsDone > 0 ? T(subsetsDone) - covered : T(1);
    return (colourSum + uncovered * background) / T(std::max(subsetsDone, 1));
}

}  // namespace lucent::spbr
