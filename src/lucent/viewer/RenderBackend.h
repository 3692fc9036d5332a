#pragma once
// The viewer's progressive image: a spbr::ProgressiveRenderer (the CPU or the GL back
// end, made by pipelines::MakeRenderer) and how its image reaches the window: the GL
// renderer draws its accumulation straight into the framebuffer, the CPU renderer's
// resolved image is uploaded as a texture. All calls on the GL thread.
#include <memory>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"
#include "lucent/spbr/FrameSettings.h"
#include "lucent/spbr/ProgressiveRenderer.h"
#include "lucent/spbr/SplatBuffer.h"

namespace lucent::viewer {

class RenderBackend {
public:
    // The gpu or the cpu back end on `buffer`, which must outlive it. Needs a current GL
    // 3.3 context either way (the cpu one shows its image through a texture).
    static Result<std::unique_ptr<RenderBackend>> Create(bool gpu, const spbr::SplatBuffer& buffer);
    ~RenderBackend();
    RenderBackend(const RenderBackend&) = delete;
    RenderBackend& operator=(const RenderBackend&) = delete;

    spbr::ProgressiveRenderer& Renderer() { return *renderer_; }
    const spbr::ProgressiveRenderer& Renderer() const { return *renderer_; }
    void Begin(const spbr::FrameSettings& settings);
    void RenderSubsets(int first, int count);  // returns when they are drawn
    int SubsetsDone() const { return renderer_->SubsetsDone(); }
    const char* Name() const { return renderer_->Name(); }
    // Shows the image in the framebuffer's columns [left, left + width), full height
    // (called inside the ImGui frame); `pixelsPerPoint`: framebuffer pixels per screen unit.
    void Present(int left, int width, int height, float pixelsPerPoint);
    // A separate full-L_R image (screenshots, sweeps); the caller calls Begin afterwards.
    ImageRGB RenderFull(const spbr::FrameSettings& settings);

private:
    RenderBackend(std::unique_ptr<spbr::ProgressiveRenderer> renderer, bool gpu, const spbr::SplatBuffer& buffer);
    std::unique_ptr<spbr::ProgressiveRenderer> renderer_;
    bool gpu_;
    const spbr::SplatBuffer& buffer_;
    ImageRGB image_;          // cpu: the resolved image, reused every frame (no page faults)
    unsigned texture_ = 0;    // cpu: its texture
    int shownSubsets_ = -1;
};

}  // namespace lucent::viewer
