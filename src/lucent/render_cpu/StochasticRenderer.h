#pragma once
// The CPU SPBR renderer (Tanaka et al.; the paper's Sect. 3.1).
//
// Each of the L_R subsets of a SplatBuffer is drawn opaquely with its own depth
// buffer; the final image is the average of the L_R subset images, which reproduces
// depth-correct transparency without sorting. Sums are integers (16-bit fixed-point
// colour per subset), so the same seed gives the same image bit for bit whatever the
// thread count and the order in which subsets finish.
//
// Cost: the subsets are drawn by a TiledRasterizer (points binned into 64x64-pixel tiles
// whose depth buffers stay in cache, see TiledRasterizer.h), so a full image costs about
// one projection and one z-buffered pass over the points, plus one accumulation per pixel
// each subset shows. Memory: 24 bytes per point of the subsets drawn in one call (at most
// 16M draws per batch), plus 16 bytes per pixel of sums.
#include <cstdint>
#include <vector>

#include "lucent/camera/Camera.h"
#include "lucent/core/Image.h"
#include "lucent/core/Progress.h"
#include "lucent/render_cpu/SplatBuffer.h"
#include "lucent/render_cpu/TiledRasterizer.h"
#include "lucent/shading/Shading.h"

namespace lucent::render_cpu {

struct FrameSettings {
    camera::Camera camera;
    shading::ShadingParams shading;
    // s, the world-space cross-section of a point (area). A constant of the render, so a
    // point's on-screen size follows its depth: side a = sqrt(s) / (pixel footprint at
    // its depth). See DefaultCrossSection.
    double crossSection = 0;
    std::uint64_t seed = 1;   // draws the k x k splat sizes for fractional a
    int threads = 0;          // 0: all hardware threads
    int maxSplatPx = 64;      // caps the side of points very near the eye (1..255)
};

// The float constants the rasterizer uses for a frame of `buffer`.
SplatConstants MakeSplatConstants(const SplatBuffer& buffer, const FrameSettings& settings);

// One pixel's area at the look-at distance, with its side scaled by pointSizePx.
double DefaultCrossSection(const camera::Camera& camera, double pointSizePx);

using RenderStats = RasterStats;

class StochasticRenderer {
public:
    // The buffer must outlive the renderer; it is only read.
    explicit StochasticRenderer(const SplatBuffer& buffer);
    ~StochasticRenderer();

    // Starts a new image (clears the accumulation).
    void Begin(const FrameSettings& settings);
    // Draws subsets [first, first + count) and adds them to the image; subsets are
    // spread over threads. Calls `progress` as subsets finish.
    void RenderSubsets(int first, int count, const ProgressFn& progress = {});
    int SubsetsDone() const { return subsetsDone_; }
    // The average of the subsets drawn so far (the background where none was drawn).
    ImageRGB Resolve() const;
    void Resolve(ImageRGB& out) const;  // the same into `out`, reusing its memory
    const RenderStats& Stats() const { return stats_; }

    // Begin + all L_R subsets + Resolve.
    ImageRGB Render(const FrameSettings& settings, const ProgressFn& progress = {});

private:
    const SplatBuffer& buffer_;
    FrameSettings settings_;
    int threads_ = 1;
    TiledRasterizer rasterizer_;
    TiledSums sums_;  // R, G, B and coverage summed over the subsets drawn
    int subsetsDone_ = 0;
    RenderStats stats_;
};

// One plain z-buffered pass over every stored point with the same shading and splats:
// the opaque image, and the baseline the SPBR cost is measured against.
ImageRGB RenderOpaque(const SplatBuffer& buffer, const FrameSettings& settings, RenderStats* stats = nullptr);

}  // namespace lucent::render_cpu
