#include "lucent/viewer/RenderBackend.h"

#include <cstdint>

#include <epoxy/gl.h>
#include <imgui.h>

#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/render_gpu/GlRenderer.h"

namespace lucent::viewer {
namespace {

class GpuBackend final : public RenderBackend {
public:
    explicit GpuBackend(std::unique_ptr<render_gpu::GlRenderer> renderer) : renderer_(std::move(renderer)) {}
    void Begin(const spbr::FrameSettings& s) override { renderer_->Begin(s); }
    void RenderSubsets(int first, int count) override {
        renderer_->RenderSubsets(first, count);
        renderer_->Finish();  // so the frame budget measures the drawing, not the queueing
    }
    int SubsetsDone() const override { return renderer_->SubsetsDone(); }
    void Present(int w, int h) override {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        renderer_->DrawResolved(0, 0, w, h);
    }
    ImageRGB RenderFull(const spbr::FrameSettings& s) override { return renderer_->Render(s); }
    const char* Name() const override { return "gpu"; }

private:
    std::unique_ptr<render_gpu::GlRenderer> renderer_;
};

class CpuBackend final : public RenderBackend {
public:
    explicit CpuBackend(const spbr::SplatBuffer& buffer) : buffer_(buffer), renderer_(buffer) {
        glGenTextures(1, &texture_);
        glBindTexture(GL_TEXTURE_2D, texture_);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glBindTexture(GL_TEXTURE_2D, 0);
    }
    ~CpuBackend() override { glDeleteTextures(1, &texture_); }
    void Begin(const spbr::FrameSettings& s) override {
        renderer_.Begin(s);
        shownSubsets_ = -1;
    }
    void RenderSubsets(int first, int count) override { renderer_.RenderSubsets(first, count); }
    int SubsetsDone() const override { return renderer_.SubsetsDone(); }
    void Present(int w, int h) override {
        if (renderer_.SubsetsDone() != shownSubsets_) {
            renderer_.Resolve(image_);  // into the same memory every frame: no page faults
            glBindTexture(GL_TEXTURE_2D, texture_);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, image_.width, image_.height, 0, GL_RGB, GL_FLOAT, image_.rgb.data());
            glBindTexture(GL_TEXTURE_2D, 0);
            shownSubsets_ = renderer_.SubsetsDone();
        }
        const ImVec2 size = ImGui::GetIO().DisplaySize;
        (void)w, (void)h;
        ImGui::GetBackgroundDrawList()->AddImage(reinterpret_cast<ImTextureID>(std::intptr_t(texture_)), ImVec2(0, 0), size);
    }
    ImageRGB RenderFull(const spbr::FrameSettings& s) override {
        render_cpu::StochasticRenderer full(buffer_);
        return full.Render(s);
    }
    const char* Name() const override { return "cpu"; }

private:
    const spbr::SplatBuffer& buffer_;
    render_cpu::StochasticRenderer renderer_;
    ImageRGB image_;
    GLuint texture_ = 0;
    int shownSubsets_ = -1;
};

}  // namespace

Result<std::unique_ptr<RenderBackend>> MakeRenderBackend(bool gpu, const spbr::SplatBuffer& buffer) {
    if (!gpu) return std::unique_ptr<RenderBackend>(std::make_unique<CpuBackend>(buffer));
    auto renderer = render_gpu::GlRenderer::Create(buffer);
    if (!renderer) return Fail(renderer.error());
    return std::unique_ptr<RenderBackend>(std::make_unique<GpuBackend>(std::move(*renderer)));
}

}  // namespace lucent::viewer
