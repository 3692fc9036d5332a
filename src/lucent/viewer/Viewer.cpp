#include "lucent/viewer/Viewer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include <epoxy/gl.h>
// GLFW after epoxy: epoxy provides the GL declarations.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <Eigen/Geometry>
#include <fmt/core.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include "lucent/io/PngFile.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/render_gpu/GlRenderer.h"
#include "lucent/render_gpu/HeadlessContext.h"
#include "lucent/viewer/Picking.h"
#include "lucent/viewer/ViewState.h"

namespace lucent::viewer {
namespace {

using Clock = std::chrono::steady_clock;
using render_cpu::FrameSettings;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// The progressive image, drawn by either renderer. All calls on the GL thread.
class RenderBackend {
public:
    virtual ~RenderBackend() = default;
    virtual void Begin(const FrameSettings& settings) = 0;
    virtual void RenderSubsets(int first, int count) = 0;  // returns when they are drawn
    virtual int SubsetsDone() const = 0;
    // Shows the image over the whole framebuffer (called inside the ImGui frame).
    virtual void Present(int framebufferWidth, int framebufferHeight) = 0;
    // A separate full-L_R image (screenshots, sweeps); the caller calls Begin afterwards.
    virtual ImageRGB RenderFull(const FrameSettings& settings) = 0;
    virtual const char* Name() const = 0;
};

class GpuBackend final : public RenderBackend {
public:
    explicit GpuBackend(std::unique_ptr<render_gpu::GlRenderer> renderer) : renderer_(std::move(renderer)) {}
    void Begin(const FrameSettings& s) override { renderer_->Begin(s); }
    void RenderSubsets(int first, int count) override {
        renderer_->RenderSubsets(first, count);
        renderer_->Finish();  // so the frame budget measures the drawing, not the queueing
    }
    int SubsetsDone() const override { return renderer_->SubsetsDone(); }
    void Present(int w, int h) override {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        renderer_->DrawResolved(0, 0, w, h);
    }
    ImageRGB RenderFull(const FrameSettings& s) override { return renderer_->Render(s); }
    const char* Name() const override { return "gpu"; }

private:
    std::unique_ptr<render_gpu::GlRenderer> renderer_;
};

class CpuBackend final : public RenderBackend {
public:
    explicit CpuBackend(const render_cpu::SplatBuffer& buffer) : buffer_(buffer), renderer_(buffer) {
        glGenTextures(1, &texture_);
        glBindTexture(GL_TEXTURE_2D, texture_);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glBindTexture(GL_TEXTURE_2D, 0);
    }
    ~CpuBackend() override { glDeleteTextures(1, &texture_); }
    void Begin(const FrameSettings& s) override {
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
    ImageRGB RenderFull(const FrameSettings& s) override {
        render_cpu::StochasticRenderer full(buffer_);
        return full.Render(s);
    }
    const char* Name() const override { return "cpu"; }

private:
    const render_cpu::SplatBuffer& buffer_;
    render_cpu::StochasticRenderer renderer_;
    ImageRGB image_;
    GLuint texture_ = 0;
    int shownSubsets_ = -1;
};

bool SameFrame(const FrameSettings& a, const FrameSettings& b) {
    const auto& c = a.camera;
    const auto& d = b.camera;
    return c.eye == d.eye && c.lookAt == d.lookAt && c.up == d.up && c.fovYDegrees == d.fovYDegrees &&
           c.orthographic == d.orthographic && c.orthoHeight == d.orthoHeight && c.width == d.width &&
           c.height == d.height && a.shading.kd == b.shading.kd && a.shading.ka == b.shading.ka &&
           a.shading.background == b.shading.background && a.shading.lightWorld == b.shading.lightWorld &&
           a.shading.enabled == b.shading.enabled && a.crossSection == b.crossSection && a.seed == b.seed;
}

std::string LightText(const Eigen::Vector3d& d) { return fmt::format("{:.6f},{:.6f},{:.6f}", d.x(), d.y(), d.z()); }

// The first name `stem-NNNN.ext` in `dir` not taken yet.
std::filesystem::path FreshName(const std::filesystem::path& dir, std::string_view stem, std::string_view ext) {
    for (int i = 0;; ++i) {
        auto p = dir / fmt::format("{}-{:04d}{}", stem, i, ext);
        if (!std::filesystem::exists(p)) return p;
    }
}

constexpr const char* kViewPresets[] = {"front", "back", "left", "right", "top", "bottom",
                                        "front-left", "front-right", "front-top", "top-left", "top-right"};
constexpr const char* kWorldPresets[] = {"top", "bottom", "+x", "-x", "+y", "-y", "+z", "-z"};

class App {
public:
    App(PointCloud cloud, const pipelines::RenderRequest& request, const ViewerOptions& options,
        const std::function<void(std::string_view)>& log, const std::function<void(std::string_view)>& warn)
        : cloud_(std::move(cloud)), request_(request), options_(options), log_(log), warn_(warn) {}

    ~App() {
        backend_.reset();
        if (imguiReady_) {
            ImGui_ImplOpenGL3_Shutdown();
            ImGui_ImplGlfw_Shutdown();
            ImGui::DestroyContext();
        }
        if (window_) glfwDestroyWindow(window_);
        if (glfwReady_) glfwTerminate();
    }

    Result<void> Run();

private:
    Result<void> OpenWindow();
    Result<void> Prepare(bool keepCamera);
    FrameSettings CurrentFrame(int width, int height) const;
    void HandleMouse();
    void Panel();
    void LightWidget();
    void SetLightFromView(const Eigen::Vector3d& viewDir);
    Eigen::Vector3d LightInView() const;
    void Pick(int px, int py);
    void ApplyPickedLayer();
    void DrawPickMarker();
    void Screenshot(int scale);
    void ExportSweep();
    void Note(std::string text) {
        status_ = text;
        if (log_) log_(text);
    }
    std::string Command() const;

    PointCloud cloud_;  // cleaned by the first PrepareRender (normals estimated if absent)
    std::vector<float> areaPerPoint_;  // the density estimate, kept across rebuilds
    pipelines::RenderRequest request_;  // the current parameters (light as x,y,z text)
    ViewerOptions options_;
    std::function<void(std::string_view)> log_, warn_;

    GLFWwindow* window_ = nullptr;
    bool glfwReady_ = false, imguiReady_ = false;
    std::string glRenderer_;
    bool useGpu_ = true;

    pipelines::PreparedRender prepared_;
    std::unique_ptr<RenderBackend> backend_;
    camera::Camera camera_;
    Eigen::Vector3d lightDir_{0, 0, 1};  // in request_.lightSpace
    FrameSettings shown_;
    bool haveShown_ = false;
    double msPerSubset_ = 5;
    bool moving_ = false;
    int framesSinceMove_ = 0;

    bool sweeping_ = false;
    float sweepDegreesPerSecond_ = 45;
    int sweepFrames_ = 72;
    int screenshotScale_ = 1;
    float opacityUi_ = 0.5f;
    bool opacityOn_ = true;
    int repeatUi_ = 100;
    float pointSizeUi_ = 1;
    bool rebuild_ = false, rebuildKeepsS_ = true;

    PickResult pick_;
    int pickLayer_ = -1, pickPx_ = -1000, pickPy_ = -1000;
    std::string status_, command_;
    char viewPath_[512] = "view.json";
    Clock::time_point lastFrame_ = Clock::now();
    bool autoActionsDone_ = false;

    // The "timing" auto action: orbit for a number of frames as a user dragging would,
    // then time the refinement to convergence once still; one line reports both.
    struct Timing {
        static constexpr int kFrames = 60;
        int framesLeft = 0;
        std::vector<double> frameMs;
        std::vector<int> subsets;  // drawn in each moving frame
        Clock::time_point stillSince;
        bool waitingToConverge = false;
        bool Running() const { return framesLeft > 0 || waitingToConverge; }
    } timing_;
    void TimingStep(double frameSeconds, int subsetsThisFrame);

    Result<void> RunAutoActions(int fw, int fh);
};

void App::TimingStep(double frameSeconds, int subsetsThisFrame) {
    if (timing_.framesLeft > 0) {
        // dt of this loop pass measures the previous frame whole (events, drawing, swap).
        if (!timing_.subsets.empty()) timing_.frameMs.push_back(frameSeconds * 1000);
        timing_.subsets.push_back(subsetsThisFrame);
        if (--timing_.framesLeft == 0) {
            timing_.stillSince = Clock::now();
            timing_.waitingToConverge = true;
        }
        return;
    }
    if (backend_->SubsetsDone() < request_.repeat) return;
    timing_.waitingToConverge = false;
    const double converge = Seconds(timing_.stillSince, Clock::now());
    std::vector<double> ms = timing_.frameMs;
    std::sort(ms.begin(), ms.end());
    const double median = ms.empty() ? 0.0 : ms[ms.size() / 2];
    double subsets = 0;
    for (int k : timing_.subsets) subsets += k;
    subsets /= double(std::max<std::size_t>(timing_.subsets.size(), 1));
    Note(fmt::format("timing ({} back end, {}x{}, {} points, L_R = {}): orbiting, median frame {:.1f} ms ({:.0f} fps) "
                     "over {} frames, {:.1f} subsets a frame; converged {:.2f} s after stopping",
                     backend_->Name(), camera_.width, camera_.height, prepared_.report.points, request_.repeat, median,
                     median > 0 ? 1000 / median : 0.0, ms.size(), subsets, converge));
}

Result<void> App::RunAutoActions(int fw, int fh) {
    for (const std::string& action : options_.autoActions) {
        if (action == "pick") {
            Pick(fw / 2, fh / 2);
            if (pickLayer_ < 0) return Fail("auto pick: no point at the window centre");
        } else if (action == "screenshot") {
            Screenshot(2);
        } else if (action == "sweep") {
            sweepFrames_ = 4;
            ExportSweep();
        } else if (action == "save-view") {
            ViewState v{camera_, request_};
            v.request.light = LightText(lightDir_);
            LUCENT_TRY(SaveView(v, options_.outputDir / viewPath_));
        } else if (action == "load-view") {
            auto v = LoadView(options_.outputDir / viewPath_, ViewState{camera_, request_});
            if (!v) return Fail(v.error());
            Note("view loaded");
        } else if (action == "copy-command") {
            Note(Command());
        } else if (action == "timing") {
            timing_ = {};
            timing_.framesLeft = Timing::kFrames;
        } else {
            return Fail("unknown auto action '" + action + "'");
        }
    }
    haveShown_ = false;  // render the window image again after the actions
    return {};
}

Result<void> App::OpenWindow() {
    if (!glfwInit()) return Fail("no window system (glfwInit failed; no DISPLAY?): use `lucent render`, or `lucent view --headless`");
    glfwReady_ = true;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);  // macOS needs it for 4.1 core
    window_ = glfwCreateWindow(request_.width, request_.height, "Lucent", nullptr, nullptr);
    if (!window_) return Fail("no OpenGL 3.3 core context for a window: use `lucent render` (CPU) instead");
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(0);  // progressive refinement paces itself
    glRenderer_ = render_gpu::CurrentRenderer();
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    imguiReady_ = true;
    return {};
}

Result<void> App::Prepare(bool keepCamera) {
    auto prepared = pipelines::PrepareRender(cloud_, request_, warn_, options_.progress, &areaPerPoint_);
    if (!prepared) return Fail(prepared.error());
    backend_.reset();  // it reads the old buffer
    prepared_ = std::move(*prepared);
    if (!keepCamera) camera_ = prepared_.report.camera;
    if (useGpu_) {
        auto gpu = render_gpu::GlRenderer::Create(prepared_.buffer);
        if (!gpu) return Fail(gpu.error());
        backend_ = std::make_unique<GpuBackend>(std::move(*gpu));
    } else {
        backend_ = std::make_unique<CpuBackend>(prepared_.buffer);
    }
    haveShown_ = false;
    pick_ = {};
    pickLayer_ = -1;
    return {};
}

FrameSettings App::CurrentFrame(int width, int height) const {
    camera::Camera c = camera_;
    // A larger screenshot keeps the view: the same field of view, more pixels, and the
    // same world-space point size s (so the same opacity).
    c.width = width, c.height = height;
    pipelines::RenderRequest r = request_;
    r.light = LightText(lightDir_);
    return pipelines::MakeFrameSettings(r, c, prepared_.frame.crossSection);
}

Eigen::Vector3d App::LightInView() const {
    if (request_.lightSpace == shading::LightSpace::View) return lightDir_;
    return camera_.ViewFromWorld() * lightDir_;
}

void App::SetLightFromView(const Eigen::Vector3d& viewDir) {
    const Eigen::Vector3d v = viewDir.normalized();
    lightDir_ = request_.lightSpace == shading::LightSpace::View ? v : Eigen::Vector3d(camera_.ViewFromWorld().transpose() * v);
}

// Sphere point under (x, y) in [-1, 1]^2, y up: the front hemisphere, rim beyond.
Eigen::Vector3d SpherePoint(double x, double y) {
    const double d = x * x + y * y;
    if (d >= 1) return Eigen::Vector3d(x, y, 0).normalized();
    return {x, y, std::sqrt(1 - d)};
}

void App::HandleMouse() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) return;
    const ImVec2 scale = io.DisplayFramebufferScale;
    const double w = io.DisplaySize.x, h = io.DisplaySize.y;
    const double dx = io.MouseDelta.x, dy = io.MouseDelta.y;
    const Eigen::Vector3d up = camera_.up.normalized();
    if (io.KeyCtrl && ImGui::IsMouseClicked(0)) {
        Pick(int(io.MousePos.x * scale.x), int(io.MousePos.y * scale.y));
        return;
    }
    if (io.KeyCtrl && io.MouseWheel != 0 && !pick_.layers.empty()) {
        const int n = int(pick_.layers.size());
        pickLayer_ = ((pickLayer_ + (io.MouseWheel < 0 ? 1 : -1)) % n + n) % n;
        ApplyPickedLayer();
        return;
    }
    if (ImGui::IsMouseDown(0) && io.KeyShift) {  // the light follows the cursor on a virtual sphere
        const double r = 0.5 * std::min(w, h);
        SetLightFromView(SpherePoint((io.MousePos.x - 0.5 * w) / r, -(io.MousePos.y - 0.5 * h) / r));
        moving_ = true;
        return;
    }
    if (ImGui::IsMouseDown(0) && (dx != 0 || dy != 0)) {  // orbit: yaw about up, pitch about right
        const Eigen::Vector3d offset = camera_.eye - camera_.lookAt;
        const Eigen::AngleAxisd yaw(-dx * 0.008, up);
        Eigen::Vector3d o = yaw * offset;
        const Eigen::Vector3d right = (camera_.lookAt - camera_.eye).cross(up).normalized();
        const Eigen::Vector3d pitched = Eigen::AngleAxisd(-dy * 0.008, yaw * right) * o;
        // Stop short of the poles: past them the view would flip over.
        if (std::abs(pitched.normalized().dot(up)) < 0.995) o = pitched;
        camera_.eye = camera_.lookAt + o;
        moving_ = true;
    }
    if ((ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2)) && (dx != 0 || dy != 0)) {  // pan in the view plane
        const double perPixel = camera_.PixelFootprintAt(camera_.LookAtDistance()) * scale.y;
        const Eigen::Vector3d shift = perPixel * (-dx * camera_.Right() + dy * camera_.TrueUp());
        camera_.eye += shift, camera_.lookAt += shift;
        moving_ = true;
    }
    if (io.MouseWheel != 0 && !io.KeyCtrl) {  // zoom: dolly toward the look-at point
        const double f = std::pow(0.85, io.MouseWheel);
        if (camera_.orthographic) camera_.orthoHeight *= f;
        else camera_.eye = camera_.lookAt + f * (camera_.eye - camera_.lookAt);
        moving_ = true;
    }
}

void App::Pick(int px, int py) {
    const bool again = std::abs(px - pickPx_) <= 3 && std::abs(py - pickPy_) <= 3 && !pick_.layers.empty();
    if (again) {  // the same spot: the next layer behind
        pickLayer_ = (pickLayer_ + 1) % int(pick_.layers.size());
    } else {
        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        pick_ = PickLayers(prepared_.buffer, CurrentFrame(fw, fh), px, py);
        if (pick_.layers.empty()) pick_ = PickLayers(prepared_.buffer, CurrentFrame(fw, fh), px, py, 0, 3);
        pickPx_ = px, pickPy_ = py;
        pickLayer_ = pick_.mostContributing;
    }
    if (pickLayer_ < 0) {
        Note("pick: no point under the cursor");
        return;
    }
    ApplyPickedLayer();
}

void App::ApplyPickedLayer() {
    const PickedLayer& layer = pick_.layers[std::size_t(pickLayer_)];
    if (layer.normal.norm() == 0) {
        Note("pick: the cloud has no normals there");
        return;
    }
    // World space, so the highlight stays on this surface while the user orbits.
    request_.lightSpace = shading::LightSpace::World;
    lightDir_ = layer.normal;
    status_ = fmt::format("picked layer {} of {} (wins {} of {} subsets) at {:.3f},{:.3f},{:.3f}; light {:.3f},{:.3f},{:.3f} (world)",
                          pickLayer_ + 1, pick_.layers.size(), layer.subsetsWon, request_.repeat, layer.position.x(),
                          layer.position.y(), layer.position.z(), layer.normal.x(), layer.normal.y(), layer.normal.z());
}

void App::DrawPickMarker() {
    if (pickLayer_ < 0 || pickLayer_ >= int(pick_.layers.size())) return;
    const PickedLayer& layer = pick_.layers[std::size_t(pickLayer_)];
    const ImGuiIO& io = ImGui::GetIO();
    const camera::PixelProjection pr = camera::MakePixelProjection(CurrentFrame(int(io.DisplaySize.x * io.DisplayFramebufferScale.x),
                                                                                int(io.DisplaySize.y * io.DisplayFramebufferScale.y)).camera,
                                                                   Eigen::Vector3d::Zero());
    auto project = [&](const Eigen::Vector3d& p, ImVec2& out) {
        const Eigen::Vector3f d = p.cast<float>() - pr.eye;
        const float depth = d.dot(pr.forward);
        if (!pr.orthographic && depth <= 0) return false;
        const float s = pr.orthographic ? pr.pxPerWorld : pr.focalPx / depth;
        out = ImVec2((pr.cx + s * d.dot(pr.right)) / io.DisplayFramebufferScale.x,
                     (pr.cy - s * d.dot(pr.up)) / io.DisplayFramebufferScale.y);
        return true;
    };
    ImVec2 a, b;
    const double length = 40 * camera_.PixelFootprintAt(std::max(layer.depth, 1e-9));
    if (!project(layer.position, a)) return;
    ImDrawList* dl = ImGui::GetForegroundDrawList();
    dl->AddCircle(a, 6, IM_COL32(255, 255, 0, 255), 16, 2);
    if (layer.normal.norm() > 0 && project(layer.position + length * layer.normal, b))
        dl->AddLine(a, b, IM_COL32(255, 255, 0, 255), 2);
}

void App::LightWidget() {
    const float size = 120;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##light", ImVec2(size, size));
    const ImVec2 c(origin.x + size / 2, origin.y + size / 2);
    const float r = size / 2 - 4;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddCircleFilled(c, r, IM_COL32(50, 50, 60, 255), 48);
    dl->AddCircle(c, r, IM_COL32(160, 160, 170, 255), 48);
    const Eigen::Vector3d v = LightInView();
    const ImVec2 dot(c.x + float(v.x()) * r, c.y - float(v.y()) * r);
    dl->AddCircleFilled(dot, 5, v.z() >= 0 ? IM_COL32(255, 230, 120, 255) : IM_COL32(120, 110, 60, 255));
    if (ImGui::IsItemActive()) {
        const ImVec2 m = ImGui::GetIO().MousePos;
        SetLightFromView(SpherePoint((m.x - c.x) / r, -(m.y - c.y) / r));
        moving_ = true;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("drag: light direction (view space: x right, y up, z toward you)");
}

std::string App::Command() const {
    pipelines::RenderRequest r = request_;
    r.light = LightText(lightDir_);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    r.width = fw, r.height = fh;
    camera::Camera c = camera_;
    c.width = fw, c.height = fh;
    std::string cmd = "lucent render";
    for (const auto& in : options_.inputs) cmd.append(" ").append(in.string());
    // The equivalent options keep s only through --point-size at the look-at distance:
    // state it for this camera so the command reproduces the opacity too.
    r.pointSizePx = std::sqrt(prepared_.frame.crossSection) / c.PixelFootprintAt(c.LookAtDistance());
    return cmd + pipelines::EquivalentOptions(r, c) + " -o view.png";
}

void App::Screenshot(int scale) {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const ImageRGB image = backend_->RenderFull(CurrentFrame(fw * scale, fh * scale));
    haveShown_ = false;  // the renderer's targets were resized: start the window image again
    const auto path = FreshName(options_.outputDir, "lucent-shot", ".png");
    if (auto ok = io::WritePng(image, path, {{"lucent:command", Command()}}); !ok) Note(ok.error());
    else Note(fmt::format("screenshot {}x{} at L_R = {} -> {}", image.width, image.height, request_.repeat, path.string()));
}

void App::ExportSweep() {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window_, &fw, &fh);
    const auto dir = FreshName(options_.outputDir, "lucent-sweep", "");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
        Note(fmt::format("{}: cannot create the folder: {}", dir.string(), ec.message()));
        return;
    }
    const Eigen::Vector3d axis = request_.lightSpace == shading::LightSpace::World ? camera_.up.normalized()
                                                                                   : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d start = lightDir_;
    for (int f = 0; f < sweepFrames_; ++f) {
        lightDir_ = Eigen::AngleAxisd(2 * std::numbers::pi * f / sweepFrames_, axis) * start;
        const ImageRGB image = backend_->RenderFull(CurrentFrame(fw, fh));
        if (auto ok = io::WritePng(image, dir / fmt::format("frame-{:04d}.png", f)); !ok) {
            Note(ok.error());
            break;
        }
    }
    lightDir_ = start;
    haveShown_ = false;
    Note(fmt::format("sweep: {} frames at L_R = {} in {}; video: ffmpeg -framerate 24 -i {}/frame-%04d.png -pix_fmt yuv420p "
                     "-c:v libx264 {}.mp4",
                     sweepFrames_, request_.repeat, dir.string(), dir.string(), dir.string()));
}

void App::Panel() {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(330, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("Lucent");
    ImGui::Text("%s back end (%s)", backend_->Name(), glRenderer_.c_str());
    ImGui::Text("%zu points, %d / %d subsets", prepared_.report.points, backend_->SubsetsDone(), request_.repeat);
    ImGui::ProgressBar(float(backend_->SubsetsDone()) / float(std::max(request_.repeat, 1)));
    ImGui::Text("%.1f ms per subset, %.0f fps", msPerSubset_, double(ImGui::GetIO().Framerate));

    if (ImGui::CollapsingHeader("Light", ImGuiTreeNodeFlags_DefaultOpen)) {
        LightWidget();
        int space = request_.lightSpace == shading::LightSpace::View ? 0 : 1;
        ImGui::SameLine();
        ImGui::BeginGroup();
        if (ImGui::RadioButton("view space", &space, 0) || ImGui::RadioButton("world space", &space, 1)) {
            const Eigen::Vector3d v = LightInView();  // keep the lighting, change what it follows
            request_.lightSpace = space == 0 ? shading::LightSpace::View : shading::LightSpace::World;
            SetLightFromView(v);
        }
        const bool view = request_.lightSpace == shading::LightSpace::View;
        if (ImGui::BeginCombo("preset", "choose")) {
            const auto* presets = view ? kViewPresets : kWorldPresets;
            const std::size_t n = view ? std::size(kViewPresets) : std::size(kWorldPresets);
            for (std::size_t i = 0; i < n; ++i)
                if (ImGui::Selectable(presets[i]))
                    if (auto l = shading::ParseLight(presets[i], request_.lightSpace, camera_.up)) lightDir_ = l->direction;
            ImGui::EndCombo();
        }
        ImGui::EndGroup();
        ImGui::Checkbox("sweep", &sweeping_);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(120);
        ImGui::SliderFloat("deg/s", &sweepDegreesPerSecond_, -180, 180, "%.0f");
        ImGui::SetNextItemWidth(120);
        ImGui::SliderInt("frames", &sweepFrames_, 8, 360);
        ImGui::SameLine();
        if (ImGui::Button("export sweep")) ExportSweep();
        if (!pick_.layers.empty()) ImGui::TextWrapped("Ctrl+click: pick; again or Ctrl+wheel: layer %d of %zu", pickLayer_ + 1, pick_.layers.size());
        else ImGui::TextDisabled("Ctrl+click a surface to light it");
    }
    if (ImGui::CollapsingHeader("Shading", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SliderFloat("k_d", &request_.kd, 0, 1);
        ImGui::SliderFloat("k_a", &request_.ka, 0, 1);
        ImGui::Checkbox("shading", &request_.shading);
        ImGui::ColorEdit3("background", request_.background.data());
        ImGui::SameLine();
        if (ImGui::SmallButton("B")) request_.background = {0, 0, 0};
        ImGui::SameLine();
        if (ImGui::SmallButton("W")) request_.background = {1, 1, 1};
    }
    if (ImGui::CollapsingHeader("Points (rebuilds the buffer)", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SliderInt("L_R", &repeatUi_, 1, 1000);
        if (ImGui::IsItemDeactivatedAfterEdit()) rebuild_ = true, rebuildKeepsS_ = true;
        ImGui::Checkbox("##opacityOn", &opacityOn_);
        if (ImGui::IsItemDeactivatedAfterEdit()) rebuild_ = true, rebuildKeepsS_ = true;
        ImGui::SameLine();
        ImGui::SliderFloat("opacity", &opacityUi_, 0.01f, 0.99f);
        if (ImGui::IsItemDeactivatedAfterEdit()) rebuild_ = true, rebuildKeepsS_ = true;
        ImGui::SliderFloat("point size", &pointSizeUi_, 0.25f, 16.f, "%.2f px");
        if (ImGui::IsItemDeactivatedAfterEdit()) rebuild_ = true, rebuildKeepsS_ = false;
        ImGui::TextDisabled("s = %.3g (fixed while zooming)", prepared_.frame.crossSection);
    }
    if (ImGui::CollapsingHeader("Camera & output", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (ImGui::Checkbox("orthographic", &camera_.orthographic) && camera_.orthographic)
            camera_.orthoHeight = 2 * camera_.LookAtDistance() * std::tan(0.5 * camera_.fovYDegrees * std::numbers::pi / 180);
        float fov = float(camera_.fovYDegrees);
        if (!camera_.orthographic && ImGui::SliderFloat("fov", &fov, 5, 120)) camera_.fovYDegrees = fov;
        if (ImGui::Button("reset view")) camera_ = prepared_.report.camera;
        ImGui::SetNextItemWidth(80);
        ImGui::Combo("##scale", &screenshotScale_, "1x\0002x\0003x\0004x\0");
        ImGui::SameLine();
        if (ImGui::Button("screenshot")) Screenshot(screenshotScale_ + 1);
        ImGui::SameLine();
        if (ImGui::Button("copy as command")) {
            command_ = Command();
            glfwSetClipboardString(window_, command_.c_str());
            Note(command_);
        }
        ImGui::InputText("view file", viewPath_, sizeof viewPath_);
        if (ImGui::Button("save view")) {
            ViewState v{camera_, request_};
            v.request.light = LightText(lightDir_);
            const std::filesystem::path p = options_.outputDir / viewPath_;
            if (auto ok = SaveView(v, p); !ok) Note(ok.error());
            else Note("view saved to " + p.string());
        }
        ImGui::SameLine();
        if (ImGui::Button("load view")) {
            const std::filesystem::path p = options_.outputDir / viewPath_;
            auto v = LoadView(p, ViewState{camera_, request_});
            if (!v) {
                Note(v.error());
            } else {
                const bool rebuild = v->request.repeat != request_.repeat || v->request.opacity != request_.opacity ||
                                     v->request.pointSizePx != request_.pointSizePx;
                const int w = camera_.width, h = camera_.height;
                camera_ = v->camera;
                camera_.width = w, camera_.height = h;
                request_ = v->request;
                if (auto l = shading::ParseLight(request_.light.empty() ? "front" : request_.light, request_.lightSpace,
                                                 camera_.up))
                    lightDir_ = l->direction;
                repeatUi_ = request_.repeat, opacityOn_ = bool(request_.opacity);
                opacityUi_ = float(request_.opacity.value_or(0.5)), pointSizeUi_ = float(request_.pointSizePx);
                if (rebuild) rebuild_ = true, rebuildKeepsS_ = false;
                Note("view loaded from " + p.string());
            }
        }
    }
    if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
    ImGui::End();
}

Result<void> App::Run() {
    LUCENT_TRY(OpenWindow());
    useGpu_ = options_.backend == Backend::Gpu ||
              (options_.backend == Backend::Auto && !render_gpu::IsSoftwareRenderer(glRenderer_));
    if (options_.backend == Backend::Gpu && epoxy_gl_version() < 33)
        return Fail("the window's OpenGL is older than 3.3: use --backend cpu or `lucent render`");
    if (!options_.viewFile.empty()) {
        ViewState defaults;
        defaults.request = request_;
        auto v = LoadView(options_.viewFile, defaults);
        if (!v) return Fail(v.error());
        request_ = v->request;
    }
    repeatUi_ = request_.repeat, opacityOn_ = bool(request_.opacity);
    opacityUi_ = float(request_.opacity.value_or(0.5)), pointSizeUi_ = float(request_.pointSizePx);
    LUCENT_TRY(Prepare(false));
    lightDir_ = pipelines::RequestLight(request_).direction;
    int frames = 0;
    int subsetsThisFrame = 0;
    while (!glfwWindowShouldClose(window_)) {
        const bool converged = haveShown_ && backend_->SubsetsDone() >= request_.repeat && !sweeping_;
        if (converged && options_.autoFrames == 0) glfwWaitEventsTimeout(0.25);  // idle: no busy loop
        else glfwPollEvents();
        const auto now = Clock::now();
        const double dt = Seconds(lastFrame_, now);
        lastFrame_ = now;

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        moving_ = false;
        HandleMouse();
        if (timing_.framesLeft > 0) {  // a steady orbit, 0.5 degrees a frame, about the up axis
            camera_.eye = camera_.lookAt + Eigen::AngleAxisd(0.5 * std::numbers::pi / 180, camera_.up.normalized()) *
                                               (camera_.eye - camera_.lookAt);
            moving_ = true;
        }
        if (sweeping_) {
            const Eigen::Vector3d axis = request_.lightSpace == shading::LightSpace::World ? camera_.up.normalized()
                                                                                           : Eigen::Vector3d::UnitY();
            lightDir_ = Eigen::AngleAxisd(sweepDegreesPerSecond_ * std::numbers::pi / 180 * dt, axis) * lightDir_;
            moving_ = true;
        }
        Panel();
        if (rebuild_) {
            rebuild_ = false;
            request_.repeat = repeatUi_;
            request_.opacity = opacityOn_ ? std::optional<double>(opacityUi_) : std::nullopt;
            request_.pointSizePx = pointSizeUi_;
            // Keeping s: derive it from the camera it was derived from; a new point size:
            // from the current camera.
            const camera::Camera sCamera = rebuildKeepsS_ ? prepared_.report.camera : camera_;
            request_.eye = sCamera.eye, request_.lookAt = sCamera.lookAt, request_.up = sCamera.up;
            request_.fovYDegrees = sCamera.fovYDegrees, request_.orthographic = sCamera.orthographic;
            request_.orthoHeight = sCamera.orthoHeight;
            request_.width = sCamera.width, request_.height = sCamera.height;
            const camera::Camera keep = camera_;
            if (auto ok = Prepare(true); !ok) return ok;
            camera_ = keep;
            Note(fmt::format("rebuilt: L_R = {}, {} stored points, {} draws", request_.repeat,
                             prepared_.report.storedSplats, prepared_.report.draws));
        }

        int fw = 0, fh = 0;
        glfwGetFramebufferSize(window_, &fw, &fh);
        if (fw > 0 && fh > 0) {
            camera_.width = fw, camera_.height = fh;
            const FrameSettings frame = CurrentFrame(fw, fh);
            if (!haveShown_ || !SameFrame(frame, shown_)) {
                backend_->Begin(frame);
                shown_ = frame;
                haveShown_ = true;
                framesSinceMove_ = 0;
            }
            // While moving, a few subsets keep the frame rate up; when still, fill in.
            const double budget = moving_ || framesSinceMove_ < 2 ? 0.03 : 0.1;
            const int left = request_.repeat - backend_->SubsetsDone();
            subsetsThisFrame = 0;
            if (left > 0) {
                const int count = std::clamp(int(budget * 1000 / std::max(msPerSubset_, 0.01)), 1, left);
                const auto t0 = Clock::now();
                backend_->RenderSubsets(backend_->SubsetsDone(), count);
                msPerSubset_ = 0.7 * msPerSubset_ + 0.3 * Seconds(t0, Clock::now()) * 1000 / count;
                subsetsThisFrame = count;
            }
            ++framesSinceMove_;
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            glViewport(0, 0, fw, fh);
            glClearColor(request_.background.x(), request_.background.y(), request_.background.z(), 1);
            glClear(GL_COLOR_BUFFER_BIT);
            backend_->Present(fw, fh);
        }
        DrawPickMarker();
        ImGui::Render();
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        ++frames;
        if (timing_.Running()) TimingStep(dt, subsetsThisFrame);
        const bool autoConverged = options_.autoFrames > 0 && frames >= options_.autoFrames &&
                                   backend_->SubsetsDone() >= request_.repeat && !timing_.Running();
        if (autoConverged && !autoActionsDone_) {
            autoActionsDone_ = true;
            if (auto ok = RunAutoActions(fw, fh); !ok) return ok;
        } else if (autoConverged) {
            ImageRGB shot(fw, fh);
            std::vector<float> rows(std::size_t(fw) * std::size_t(fh) * 3);
            glPixelStorei(GL_PACK_ALIGNMENT, 4);
            glReadPixels(0, 0, fw, fh, GL_RGB, GL_FLOAT, rows.data());
            for (int y = 0; y < fh; ++y)  // window rows run from the bottom
                std::copy_n(&rows[std::size_t(fh - 1 - y) * std::size_t(fw) * 3], std::size_t(fw) * 3,
                            &shot.rgb[std::size_t(y) * std::size_t(fw) * 3]);
            LUCENT_TRY(io::WritePng(shot, options_.autoScreenshot));
            Note(fmt::format("window {}x{} after {} frames ({} back end) -> {}; view: {}", fw, fh, frames, backend_->Name(),
                             options_.autoScreenshot.string(), Command()));
            glfwSetWindowShouldClose(window_, GLFW_TRUE);
        }
        glfwSwapBuffers(window_);
    }
    return {};
}

}  // namespace

Result<Backend> ParseBackend(std::string_view text) {
    if (text == "gpu") return Backend::Gpu;
    if (text == "cpu") return Backend::Cpu;
    if (text == "auto") return Backend::Auto;
    return Fail(fmt::format("--backend must be gpu, cpu or auto, got '{}'", text));
}

Result<void> RunViewer(PointCloud cloud, const pipelines::RenderRequest& request, const ViewerOptions& options,
                       const std::function<void(std::string_view)>& log,
                       const std::function<void(std::string_view)>& warn) {
    App app(std::move(cloud), request, options, log, warn);
    return app.Run();
}

}  // namespace lucent::viewer
