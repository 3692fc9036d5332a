#pragma once
// The CPU SPBR renderer (Tanaka et al.; the paper's Sect. 3.1).
//
// Each of the L_R subsets of a SplatBuffer is drawn opaquely with its own depth
// buffer; the final image is the average of the L_R subset images, which reproduces
// depth-correct transparency without sorting. Sums are integers (16-bit fixed-point
// colour per subset), so the same seed gives the same image bit for bit whatever the
// thread count and the order in which subsets finish.
//
// Cost: clearing and summing a whole frame per subset would dominate (L_R full-frame
// passes); instead each subset records the pixels it wrote and only those are summed and
// cleared, so a full image costs about one z-buffered pass over the points plus one
// accumulation per written pixel.
#include <cstdint>
#include <vector>

#include "lucent/camera/Camera.h"
#include "lucent/core/Image.h"
#include "lucent/core/Progress.h"
#include "lucent/render_cpu/SplatBuffer.h"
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
    int maxSplatPx = 64;      // caps the side of points very near the eye
};

// One pixel's area at the look-at distance, with its side scaled by pointSizePx.
double DefaultCrossSection(const camera::Camera& camera, double pointSizePx);

struct RenderStats {
    std::size_t draws = 0;        // point draws (a point counts once per subset it is in)
    std::size_t pixelWrites = 0;  // depth tests passed (before overwrite by nearer points)
};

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
    const RenderStats& Stats() const { return stats_; }

    // Begin + all L_R subsets + Resolve.
    ImageRGB Render(const FrameSettings& settings, const ProgressFn& progress = {});

private:
    struct Scratch;  // one per thread: depth, colour, touched pixels, integer sums
    const SplatBuffer& buffer_;
    FrameSettings settings_;
    std::vector<Scratch> scratch_;
    LargeVector<std::uint64_t> shaded_;  // this frame's colour per splat, when worth it
    int subsetsDone_ = 0;
    RenderStats stats_;
};

// One plain z-buffered pass over every stored point with the same shading and splats:
// the opaque image, and the baseline the SPBR cost is measured against.
ImageRGB RenderOpaque(const SplatBuffer& buffer, const FrameSettings& settings, RenderStats* stats = nullptr);

}  // namespace lucent::render_cpu
