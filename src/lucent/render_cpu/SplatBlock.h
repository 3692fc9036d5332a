#pragma once
// What both CPU rasterizers (TiledRasterizer, LayerRasterizer) do to a splat before it
// touches a pixel: project it, clip the squares it may cover, and shade it (Eqs. 2, 6, 7),
// 16 splats at a time so the loops vectorise. Internal to render_cpu.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <span>

#include "lucent/render_cpu/TiledRasterizer.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/spbr/SplatRules.h"

namespace lucent::render_cpu::detail {

constexpr std::uint64_t kEmptyKey = ~std::uint64_t(0);

// The float's bits, flipped so that unsigned order is float order, negative depths
// included (an orthographic view draws points behind the eye); -0 counts as +0.
inline std::uint32_t OrderedBits(float v) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(v + 0.f);
    return bits & 0x80000000u ? ~bits : bits | 0x80000000u;
}

// x.y with Eigen's association for 3-vectors, so these loops agree bit for bit with
// Eigen-based code (picking, the GPU packer's checks).
inline float Dot3(float ax, float ay, float az, float bx, float by, float bz) { return ax * bx + (ay * by + az * bz); }

// Up to kSize consecutive splats projected and shaded together: the loops below run
// over plain arrays with no branches so the compiler vectorises them (4 or 8 splats per
// instruction); the results are the same, bit for bit, as one splat at a time.
struct SplatBlock {
    static constexpr int kSize = 16;
    int count = 0;
    float depth[kSize];
    int x0[kSize], x1[kSize], y0[kSize], y1[kSize];  // pixels any square may cover; empty if not shown
    // The square: side floor(a) (or the cap), or one more with probability pHigh, so that
    // E[side^2] = a^2; it starts at (squareX, squareY), each minus shift with the larger side.
    int side[kSize], squareX[kSize], squareY[kSize], shiftX[kSize], shiftY[kSize];
    float pHigh[kSize];
    std::uint64_t colour[kSize];                     // Eqs. 2, 6, 7, 16 bits per channel
    std::uint32_t weight[kSize] = {};                // K in 16 bits, with a per-pixel background (else 0)

    // Projects splats [first, first + n) and clips the squares they may cover (side
    // floor(a) or ceil(a)) to the image; a splat behind the near plane, or too far outside
    // the image for any square to reach it, covers nothing.
    // kSquares: also what the tile pass needs (side, pHigh, square corner, shifts).
    template <bool kPerspective, bool kSquares>
    [[gnu::always_inline]] inline void Project(const spbr::Splat* splats, int n, const spbr::SplatConstants& c);
    // Projects splats [first, first + n) as Project does and clips the square each draws
    // in one subset (its side drawn by `draw`) to the image: x0..y1 hold that square,
    // empty where the splat is not shown or its side is 0 (what LayerRasterizer draws).
    template <bool kPerspective>
    [[gnu::always_inline]] inline void ProjectForSubset(const spbr::Splat* splats, int n, const spbr::SplatConstants& c,
                                                        const spbr::SplatSizeDraw& draw);
    // Where splats [0, n) lie from the eye, as Project starts with: what Shade needs, for
    // splats shaded without being projected (LayerRasterizer shades only those it shows).
    [[gnu::always_inline]] inline void Locate(const spbr::Splat* splats, int n, const spbr::SplatConstants& c);
    // Shades the splats of the last Project or Locate; kWeights: also keeps K (a per-pixel background).
    template <bool kWeights>
    [[gnu::always_inline]] inline void Shade(const spbr::Splat* splats, const spbr::SplatConstants& c);

private:
    // Splat i of the last Locate on screen: its depth, pixel position and side a (0, 0
    // and 1 where not shown: behind the near plane or too far outside for any square).
    struct Placed {
        float depth, x, y, a;
        bool shown;
    };
    template <bool kPerspective>
    [[gnu::always_inline]] inline Placed Place(int i, int n, const spbr::SplatConstants& c) const;

    float dx[kSize], dy[kSize], dz[kSize];  // eye to point
};

// The block loops compiled twice on x86-64 with GCC: for AVX2 (8 floats per instruction,
// picked at load time where the CPU has it) and for the build's baseline. No FMA in
// either, so both give the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define LUCENT_VECTOR_CLONES [[gnu::target_clones("avx2", "default")]]
#else
#define LUCENT_VECTOR_CLONES
#endif

// Project / Shade, compiled for AVX2 and the baseline on x86-64 (same bits: no FMA).
void ProjectBlock(SplatBlock& block, const spbr::Splat* splats, int n, const spbr::SplatConstants& c, bool squares);
void ProjectBlockForSubset(SplatBlock& block, const spbr::Splat* splats, int n, const spbr::SplatConstants& c,
                           const spbr::SplatSizeDraw& draw);
void ShadeBlock(SplatBlock& block, const spbr::Splat* splats, const spbr::SplatConstants& c);
// Locate, then Shade: the colours of splats [0, n) whatever their place in the buffer.
void LocateAndShadeBlock(SplatBlock& block, const spbr::Splat* splats, int n, const spbr::SplatConstants& c);

// Calls visit(begin, n) for consecutive runs of at most `block` splats covering the
// `first`-th to the `last`-th splat of `spans` (ascending, disjoint), counted over all spans.
template <class F>
void ForEachBlockInSpans(std::span<const IndexRange> spans, std::size_t first, std::size_t last, int block, F&& visit) {
    std::size_t skipped = 0;
    for (const IndexRange& r : spans) {
        const std::size_t size = r.end - r.begin;
        if (skipped + size <= first) {
            skipped += size;
            continue;
        }
        if (skipped >= last) break;
        const std::size_t b = r.begin + (first > skipped ? first - skipped : 0);
        const std::size_t e = r.begin + std::min(size, last - skipped);
        for (std::size_t i = b; i < e; i += std::size_t(block)) visit(i, int(std::min<std::size_t>(std::size_t(block), e - i)));
        skipped += size;
    }
}

}  // namespace lucent::render_cpu::detail
