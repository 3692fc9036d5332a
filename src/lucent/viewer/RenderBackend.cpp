#include "lucent/viewer/RenderBackend.h"

#include <cstdint>

#include <epoxy/gl.h>
#include <imgui.h>

#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/render_gpu/GlRenderer.h"

namespace lucent::viewer {

Result<std::unique_ptr<RenderBackend>> RenderBackend::Create(bool gpu, const spbr::SplatBuffer& buffer) {
    auto renderer = pipelines::MakeRenderer(gpu ? pipelines::Backend::Gpu : pipelines::Backend::Cpu, buffer);
    if (!renderer) return Fail(renderer.error());
    return std::unique_ptr<RenderBackend>(new RenderBackend(std::move(*renderer), gpu, buffer));
}

RenderBackend::RenderBackend(std::unique_ptr<spbr::ProgressiveRenderer> renderer, bool gpu, const spbr::SplatBuffer& buffer)
    : renderer_(std::move(renderer)), gpu_(gpu), buffer_(buffer) {
    if (gpu_) return;
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
}

RenderBackend::~RenderBackend() {
    if (texture_) glDeleteTextures(1, &texture_);
}

void RenderBackend::Begin(const spbr::FrameSettings& settings) {
    renderer_->Begin(settings);
    shownSubsets_ = -1;
}

void RenderBackend::RenderSubsets(int first, int count) {
    renderer_->RenderSubsets(first, count);
    // So the frame budget measures the drawing, not the queueing.
    if (gpu_) static_cast<render_gpu::GlRenderer&>(*renderer_).Finish();
}

void RenderBackend::Present(int left, int w, int h, float pixelsPerPoint) {
    if (gpu_) {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        static_cast<render_gpu::GlRenderer&>(*renderer_).DrawResolved(left, 0, w, h);
        return;
    }
    if (renderer_->SubsetsDone() != shownSubsets_) {
        renderer_->Resolve(image_);
        glBindTexture(GL_TEXTURE_2D, texture_);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, image_.width, image_.height, 0, GL_RGB, GL_FLOAT, image_.rgb.data());
        glBindTexture(GL_TEXTURE_2D, 0);
        shownSubsets_ = renderer_->SubsetsDone();
    }
    const ImVec2 size = ImGui::GetIO().DisplaySize;
    ImGui::GetBackgroundDrawList()->AddImage(reinterpret_cast<ImTextureID>(std::intptr_t(texture_)),
                                             ImVec2(float(left) / pixelsPerPoint, 0), size);
}

ImageRGB RenderBackend::RenderFull(const spbr::FrameSettings& settings) {
    if (gpu_) return renderer_->Render(settings);
    // A second CPU renderer, so the window's accumulation is not lost.
    auto full = pipelines::MakeRenderer(pipelines::Backend::Cpu, buffer_);
    return (*full)->Render(settings);
}

}  // namespace lucent::viewer
