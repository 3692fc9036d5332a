#pragma once
// An OpenGL 3.3 core context with no window and no X server, through EGL: Mesa's
// surfaceless platform (llvmpipe on a machine without a GPU), the device platform (the
// NVIDIA driver on a headless GPU machine), or the default display as a last resort.
// The context is current on the creating thread for the object's lifetime.
#include <memory>
#include <string>

#include "lucent/core/Result.h"

namespace lucent::render_gpu {

class HeadlessContext {
public:
    // Fails with one line naming what EGL could not do (no display, no GL 3.3 core).
    static Result<std::unique_ptr<HeadlessContext>> Create();
    ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

    // "surfaceless", "device" or "default": which EGL platform gave the display.
    const std::string& Platform() const { return platform_; }

private:
    HeadlessContext() = default;
    void* display_ = nullptr;  // EGLDisplay
    void* context_ = nullptr;  // EGLContext
    void* surface_ = nullptr;  // EGLSurface: a 1x1 pbuffer where surfaceless contexts are unsupported
    std::string platform_;
};

// Whether this thread has a current EGL context (e.g. a HeadlessContext made earlier).
bool HasCurrentEglContext();

// GL_RENDERER and GL_VERSION of the current context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
std::string CurrentRenderer();
std::string CurrentVersion();
// True for Mesa's software rasterizers (llvmpipe, softpipe, swrast).
bool IsSoftwareRenderer(const std::string& renderer);

}  // namespace lucent::render_gpu
