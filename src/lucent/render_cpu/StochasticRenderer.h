#pragma once
// The CPU SPBR renderer (Tanaka et al.; the paper's Sect. 3.1).
//
// Each of the L_R subsets of a spbr::SplatBuffer is drawn opaquely with its own depth
// buffer; the final image is the average of the L_R subset images, which reproduces
// depth-correct transparency without sorting. Sums are integers (16-bit fixed-point
// colour per subset), so the same seed gives the same image bit for bit whatever the
// thread count and the order in which subsets finish.
//
// Cost: where points are drawn in many subsets (the default opacity), the subsets are
// drawn by a TiledRasterizer (points binned into 64x64-pixel tiles whose depth buffers
// stay in cache, each point projected and shaded once per batch of subsets; memory 32
// bytes per draw of a batch, at most 16M draws); where draws are about as many as points
// (natural density), by a LayerRasterizer (each subset drawn straight into a frame-sized
// buffer; memory 36 bytes per pixel per thread). Both give the same sums bit for bit.
// Either way a full image costs about one projection and one z-buffered pass over the
// draws, plus one accumulation per pixel each subset shows, plus 16 bytes per pixel of sums.
#include <cstdint>
#include <vector>

#include "lucent/camera/Camera.h"
#include "lucent/core/Cancel.h"
#include "lucent/core/Image.h"
#include "lucent/core/Progress.h"
#include "lucent/spbr/FrameSettings.h"
#include "lucent/spbr/ProgressiveRenderer.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/spbr/SubsetSums.h"
#include "lucent/render_cpu/LayerRasterizer.h"
#include "lucent/render_cpu/TiledRasterizer.h"
#include "lucent/shading/Shading.h"

namespace lucent::render_cpu {

using RenderStats = RasterStats;

// Which rasterizer draws the subsets (the images are the same; only the time differs).
enum class RasterizerChoice {
    Automatic,  // layers where a point is drawn in at most kLayersUpToDrawsPerPoint subsets on average
                // and the frames are not much larger than the tiled records (see RenderSubsets)
    Tiled,
    Layers,
};

class StochasticRenderer final : public spbr::ProgressiveRenderer {
public:
    // Mean draws per stored point up to which LayerRasterizer is used: by CPU time it took
    // 0.74x the tiled pass at 1.0 (100M points, natural density), 1.0x at 1.37 (100M, opacity
    // 0.25; and a third of the memory) and 2.3x at 12.4 (10M, opacity 0.25), 1920x1080, 2
    // threads (bench/render_cpu/CeilingBench.cpp).
    static constexpr double kLayersUpToDrawsPerPoint = 2.0;

    // The buffer must outlive the renderer; it is only read.
    explicit StochasticRenderer(const spbr::SplatBuffer& buffer);
    ~StochasticRenderer() override;

    // Starts a new image (clears the accumulation).
    void Begin(const spbr::FrameSettings& settings) override;
    // Draws subsets [first, first + count) (clamped to the buffer's subsets) and adds
    // them to the image; subsets are spread over threads. Calls `progress` as subsets
    // finish. `cancel` is polled per batch of subsets and per tile; a call that sees it
    // stops early and counts none of its subsets as done (SubsetsDone and Sums().drawn
    // unchanged), and the sums, Stats and Resolve are then unspecified until the next
    // Begin: callers check the token.
    void RenderSubsets(int first, int count, const ProgressFn& progress, const CancelToken* cancel = nullptr);
    void RenderSubsets(int first, int count) override { RenderSubsets(first, count, ProgressFn{}); }
    int SubsetsDone() const override { return subsetsDone_; }
    int SubsetBegin() const override { return buffer_.subsetBegin; }
    int SubsetEnd() const override { return buffer_.subsetEnd; }
    const char* Name() const override { return "cpu"; }
    // The average of the subsets drawn so far (the background where none was drawn).
    ImageRGB Resolve() const;
    void Resolve(ImageRGB& out) const override;  // the same into `out`, reusing its memory
    // The integer sums of the subsets drawn so far, row-major: they add exactly to the
    // sums of other renderers over other subsets (spbr/SubsetSums.h).
    spbr::SubsetSums Sums() const;
    const RenderStats& Stats() const { return stats_; }
    // For tests and benchmarks: force one rasterizer.
    void UseRasterizer(RasterizerChoice choice) { choice_ = choice; }

    // Begin + every subset the buffer holds + Resolve. Cancelled (see RenderSubsets): the
    // image is unspecified and SubsetsDone() is 0.
    ImageRGB Render(const spbr::FrameSettings& settings, const ProgressFn& progress = {},
                    const CancelToken* cancel = nullptr);

private:
    const spbr::SplatBuffer& buffer_;
    spbr::FrameSettings settings_;
    int threads_ = 1;
    TiledRasterizer rasterizer_;
    LayerRasterizer layerRasterizer_;
    RasterizerChoice choice_ = RasterizerChoice::Automatic;
    TiledSums sums_;  // R, G, B and coverage summed over the subsets drawn
    int subsetsDone_ = 0;
    std::vector<bool> drawn_;  // per subset
    RenderStats stats_;
};

// One plain z-buffered pass over every stored point with the same shading and splats:
// the opaque image, and the baseline the SPBR cost is measured against.
ImageRGB RenderOpaque(const spbr::SplatBuffer& buffer, const spbr::FrameSettings& settings, RenderStats* stats = nullptr);

}  // namespace lucent::render_cpu
