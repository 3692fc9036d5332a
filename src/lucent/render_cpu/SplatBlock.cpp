#include "lucent/render_cpu/SplatBlock.h"

#include <cmath>

#include "lucent/shading/Shading.h"

namespace lucent::render_cpu::detail {

using spbr::kColourScale;
using spbr::Splat;
using spbr::SplatConstants;

void SplatBlock::Locate(const Splat* splats, int n, const SplatConstants& c) {
    const auto& eye = c.proj.eye;
    count = n;
    for (int i = 0; i < kSize; ++i) {
        const Splat& p = splats[i < n ? i : 0];
        dx[i] = p.x - eye.x(), dy[i] = p.y - eye.y(), dz[i] = p.z - eye.z();
    }
}

template <bool kPerspective>
SplatBlock::Placed SplatBlock::Place(int i, int n, const SplatConstants& c) const {
    const auto& pr = c.proj;
    // Positions are the whole image's pixels; the window (a tile of a print) is cut out
    // in integers after the floors, so a tile sees the very squares the whole image does.
    const float reach = float(c.maxSplat);
    const float xMin = float(c.windowX) - reach, xMax = float(c.windowX + c.width) + reach;
    const float yMin = float(c.windowY) - reach, yMax = float(c.windowY + c.height) + reach;
    const float d = Dot3(dx[i], dy[i], dz[i], pr.forward.x(), pr.forward.y(), pr.forward.z());
    const float r = Dot3(dx[i], dy[i], dz[i], pr.right.x(), pr.right.y(), pr.right.z());
    const float u = Dot3(dx[i], dy[i], dz[i], pr.up.x(), pr.up.y(), pr.up.z());
    float x, y, a;
    // Bitwise & rather than && throughout: no branches, so the loops vectorise.
    bool shown = i < n;
    if constexpr (kPerspective) {
        shown = shown & (d > c.nearDepth);
        const float inv = 1.f / d;  // inf or negative where not shown: masked below
        x = pr.cx + pr.focalPx * r * inv;
        y = pr.cy - pr.focalPx * u * inv;
        a = c.sideScale * inv;
    } else {
        x = pr.cx + pr.pxPerWorld * r;
        y = pr.cy - pr.pxPerWorld * u;
        a = c.sideScale;
    }
    shown = shown & (x > xMin) & (y > yMin) & (x < xMax) & (y < yMax);
    return {d, shown ? x : 0.f, shown ? y : 0.f, shown ? a : 1.f, shown};
}

template <bool kPerspective, bool kSquares>
void SplatBlock::Project(const Splat* splats, int n, const SplatConstants& c) {
    Locate(splats, n, c);
    const float maxSplat = float(c.maxSplat);
    const int windowX = c.windowX, windowY = c.windowY, width = c.width, height = c.height;
    for (int i = 0; i < kSize; ++i) {
        const auto [d, x, y, a, shown] = Place<kPerspective>(i, n, c);
        // The pixels a square of either side may cover (side at least 1 here).
        const spbr::SplatSide drawn = spbr::SplatSideFor(a, maxSplat);
        const bool capped = a >= maxSplat;
        const float lo = std::max(drawn.side, 1.f);
        const float hi = capped ? maxSplat : lo + 1.f;
        const float xLo = spbr::SquareStart(x, lo), xHi = spbr::SquareStart(x, hi);
        const float yLo = spbr::SquareStart(y, lo), yHi = spbr::SquareStart(y, hi);
        const int left = std::max(int(std::min(xLo, xHi)) - windowX, 0);
        const int top = std::max(int(std::min(yLo, yHi)) - windowY, 0);
        const int right = std::min(int(std::max(xLo + lo, xHi + hi)) - windowX, width);
        const int bottom = std::min(int(std::max(yLo + lo, yHi + hi)) - windowY, height);
        depth[i] = d;
        x0[i] = left, y0[i] = top;
        x1[i] = shown ? right : 0, y1[i] = shown ? bottom : 0;
        if constexpr (!kSquares) continue;
        // What the tile pass draws (floor(a) may be 0 here: then side 0 or 1).
        const float s = drawn.side;
        const float sStart = spbr::SquareStart(x, s), tStart = spbr::SquareStart(y, s);
        side[i] = int(s);
        pHigh[i] = drawn.pHigh;
        squareX[i] = int(sStart) - windowX, squareY[i] = int(tStart) - windowY;
        shiftX[i] = int(sStart - spbr::SquareStart(x, s + 1.f));
        shiftY[i] = int(tStart - spbr::SquareStart(y, s + 1.f));
    }
}

template <bool kPerspective>
void SplatBlock::ProjectForSubset(const Splat* splats, int n, const SplatConstants& c, const spbr::SplatSizeDraw& draw) {
    Locate(splats, n, c);
    std::uint32_t drawKey[kSize];
    for (int i = 0; i < kSize; ++i) drawKey[i] = splats[i < n ? i : 0].drawKey;
    const float maxSplat = float(c.maxSplat);
    const int windowX = c.windowX, windowY = c.windowY, width = c.width, height = c.height;
    for (int i = 0; i < kSize; ++i) {
        const auto [d, x, y, a, shown] = Place<kPerspective>(i, n, c);
        // The side this subset draws: floor(a), or one more with probability pHigh.
        const spbr::SplatSide drawn = spbr::SplatSideFor(a, maxSplat);
        const float s = drawn.side + (draw(drawKey[i]) < drawn.pHigh ? 1.f : 0.f);
        const int left = int(spbr::SquareStart(x, s)) - windowX, top = int(spbr::SquareStart(y, s)) - windowY;
        const int drawnSide = shown ? int(s) : 0;
        depth[i] = d;
        x0[i] = std::max(left, 0), x1[i] = std::min(left + drawnSide, width);
        y0[i] = std::max(top, 0), y1[i] = std::min(top + drawnSide, height);
    }
}

template <bool kWeights>
inline void SplatBlock::Shade(const Splat* splats, const SplatConstants& c) {
    float nx[kSize], ny[kSize], nz[kSize], org[3][kSize];
    for (int i = 0; i < kSize; ++i) {
        const Splat& p = splats[i < count ? i : 0];
        nx[i] = float(p.n[0]), ny[i] = float(p.n[1]), nz[i] = float(p.n[2]);
        org[0][i] = float(Red(p.rgba)), org[1][i] = float(Green(p.rgba)), org[2][i] = float(Blue(p.rgba));
    }
    const auto& pr = c.proj;
    float k[kSize];
    for (int i = 0; i < kSize; ++i) {
        // Eq. 2: flip n so that n.(e - p) > 0; orthographic: n.(-d) > 0.
        const bool ortho = pr.orthographic;
        const float ex = ortho ? pr.forward.x() : dx[i], ey = ortho ? pr.forward.y() : dy[i];
        const float ez = ortho ? pr.forward.z() : dz[i];
        const float facing = Dot3(nx[i], ny[i], nz[i], ex, ey, ez);
        const float lDotN = (facing > 0.f ? -1.f : 1.f) * Dot3(c.light.x(), c.light.y(), c.light.z(), nx[i], ny[i], nz[i]) *
                            (1.f / 32767.f);
        const bool noNormal = (nx[i] == 0.f) & (ny[i] == 0.f) & (nz[i] == 0.f);  // stray points stay dim
        k[i] = c.shade ? (noNormal ? c.ka : shading::LambertK(c.kd, c.ka, lDotN)) : 1.f;
    }
    std::uint32_t q[3][kSize];
    for (int ch = 0; ch < 3; ++ch)
        for (int i = 0; i < kSize; ++i) {
            const float v = shading::ShadeChannel(k[i], org[ch][i] * (1.f / 255.f), c.background[ch]);
            q[ch][i] = std::uint32_t(std::min(std::max(v, 0.f), 1.f) * kColourScale + 0.5f);
        }
    for (int i = 0; i < kSize; ++i)
        colour[i] = std::uint64_t(q[0][i]) | std::uint64_t(q[1][i]) << 16 | std::uint64_t(q[2][i]) << 32;
    if constexpr (kWeights)
        for (int i = 0; i < kSize; ++i) weight[i] = std::uint32_t(k[i] * kColourScale + 0.5f);  // K in [0, 1]
}

LUCENT_VECTOR_CLONES void ProjectBlock(SplatBlock& block, const Splat* splats, int n, const SplatConstants& c,
                                       bool squares) {
    if (c.proj.orthographic) {
        if (squares) block.Project<false, true>(splats, n, c);
        else block.Project<false, false>(splats, n, c);
    } else {
        if (squares) block.Project<true, true>(splats, n, c);
        else block.Project<true, false>(splats, n, c);
    }
}

LUCENT_VECTOR_CLONES void ProjectBlockForSubset(SplatBlock& block, const Splat* splats, int n, const SplatConstants& c,
                                                const spbr::SplatSizeDraw& draw) {
    if (c.proj.orthographic) block.ProjectForSubset<false>(splats, n, c, draw);
    else block.ProjectForSubset<true>(splats, n, c, draw);
}

LUCENT_VECTOR_CLONES void ShadeBlock(SplatBlock& block, const Splat* splats, const SplatConstants& c) {
    if (c.perPixelBackground) block.Shade<true>(splats, c);
    else block.Shade<false>(splats, c);
}

LUCENT_VECTOR_CLONES void LocateAndShadeBlock(SplatBlock& block, const Splat* splats, int n, const SplatConstants& c) {
    block.Locate(splats, n, c);
    if (c.perPixelBackground) block.Shade<true>(splats, c);
    else block.Shade<false>(splats, c);
}

}  // namespace lucent::render_cpu::detail
