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

// The uniform in [0, 1) that decides whether a splat is drawn at side + 1 in `subset`:
// larger = draw(point) < pHigh. The per-subset key is computed once per subset.
class SplatSizeDraw {
public:
    SplatSizeDraw(std::uint64_t seed, int subset) : key_(StreamKey(seed, std::uint64_t(subset) + 2)) {}
    float operator()(std::uint64_t point) const { return UnitFloat(HashWithKey(key_, point)); }

private:
    std::uint64_t key_;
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
