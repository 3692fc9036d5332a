#include "lucent/render_gpu/HeadlessContext.h"

#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

namespace lucent::render_gpu {
namespace {

constexpr const char* kHint = "(no OpenGL 3.3 here: `lucent render` renders on the CPU)";

bool HasClientExtension(const char* name) { return epoxy_has_egl_extension(EGL_NO_DISPLAY, name); }

struct Display {
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string platform;
};

// Tries surfaceless first (no GPU device needed), then the first EGL device.
Display OpenDisplay() {
    if (HasClientExtension("EGL_MESA_platform_surfaceless")) {
        EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return {d, "surfaceless"};
    }
    if (HasClientExtension("EGL_EXT_platform_device") && HasClientExtension("EGL_EXT_device_enumeration")) {
        EGLint count = 0;
        eglQueryDevicesEXT(0, nullptr, &count);
        std::vector<EGLDeviceEXT> devices(std::size_t(std::max(count, 0)));
        if (count > 0 && eglQueryDevicesEXT(count, devices.data(), &count)) {
            for (EGLDeviceEXT device : devices) {
                EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
                if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return {d, "device"};
            }
        }
    }
    EGLDisplay d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr)) return {d, "default"};
    return {};
}

}  // namespace

Result<std::unique_ptr<HeadlessContext>> HeadlessContext::Create() {
    const Display opened = OpenDisplay();
    if (opened.display == EGL_NO_DISPLAY) return Fail(std::string("egl: no display could be initialised ") + kHint);
    std::unique_ptr<HeadlessContext> ctx(new HeadlessContext);
    ctx->display_ = opened.display;
    ctx->platform_ = opened.platform;
    EGLDisplay dpy = opened.display;
    if (!eglBindAPI(EGL_OPENGL_API)) return Fail(std::string("egl: desktop OpenGL is not available ") + kHint);

    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                    EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    const bool haveConfig = eglChooseConfig(dpy, configAttribs, &config, 1, &configs) && configs > 0;
    if (!haveConfig && !epoxy_has_egl_extension(dpy, "EGL_KHR_no_config_context"))
        return Fail(std::string("egl: no OpenGL config ") + kHint);

    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext context = eglCreateContext(dpy, haveConfig ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, contextAttribs);
    if (context == EGL_NO_CONTEXT)
        return Fail(std::string("egl: could not create an OpenGL 3.3 core context ") + kHint);
    ctx->context_ = context;

    EGLSurface surface = EGL_NO_SURFACE;
    if (!epoxy_has_egl_extension(dpy, "EGL_KHR_surfaceless_context")) {
        const EGLint pbufferAttribs[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
        if (!haveConfig || (surface = eglCreatePbufferSurface(dpy, config, pbufferAttribs)) == EGL_NO_SURFACE)
            return Fail(std::string("egl: no surfaceless contexts and no pbuffer ") + kHint);
        ctx->surface_ = surface;
    }
    if (!eglMakeCurrent(dpy, surface, surface, context))
        return Fail(std::string("egl: could not make the context current ") + kHint);
    return ctx;
}

HeadlessContext::~HeadlessContext() {
    if (!display_) return;
    EGLDisplay dpy = display_;
    eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_) eglDestroySurface(dpy, surface_);
    if (context_) eglDestroyContext(dpy, context_);
    eglTerminate(dpy);
}

std::string CurrentRenderer() {
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return s ? s : "";
}

std::string CurrentVersion() {
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    return s ? s : "";
}

bool IsSoftwareRenderer(const std::string& renderer) {
    for (const char* name : {"llvmpipe", "softpipe", "swrast"})
        if (renderer.find(name) != std::string::npos) return true;
    return false;
}

bool HasCurrentEglContext() { return eglGetCurrentContext() != EGL_NO_CONTEXT; }

}  // namespace lucent::render_gpu
