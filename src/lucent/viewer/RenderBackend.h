#pragma once
// The viewer's progressive image, drawn by either renderer: "gpu" with GlRenderer, "cpu"
// with StochasticRenderer, its image shown as a texture. All calls on the GL thread.
#include <memory>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"
#include "lucent/spbr/FrameSettings.h"
#include "lucent/spbr/SplatBuffer.h"

namespace lucent::viewer {

class RenderBackend {
public:
    virtual ~RenderBackend() = default;
    virtual void Begin(const spbr::FrameSettings& settings) = 0;
    virtual void RenderSubsets(int first, int count) = 0;  // returns when they are drawn
    virtual int SubsetsDone() const = 0;
    // Shows the image over the whole framebuffer (called inside the ImGui frame).
    virtual void Present(int framebufferWidth, int framebufferHeight) = 0;
    // A separate full-L_R image (screenshots, sweeps); the caller calls Begin afterwards.
    virtual ImageRGB RenderFull(const spbr::FrameSettings& settings) = 0;
    virtual const char* Name() const = 0;
};

// The gpu or the cpu back end on `buffer`, which must outlive it. Needs a current GL
// 3.3 context either way (the cpu one shows its image through a texture).
Result<std::unique_ptr<RenderBackend>> MakeRenderBackend(bool gpu, const spbr::SplatBuffer& buffer);

}  // namespace lucent::viewer
