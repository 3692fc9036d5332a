#include "lucent/viewer/Viewer.h"

#include <charconv>
#include <algorithm>
#include <cmath>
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

#include "lucent/camera/OrbitController.h"
#include "lucent/io/PngFile.h"
#include "lucent/render_gpu/HeadlessContext.h"
#include "lucent/pipelines/Export.h"
#include "lucent/viewer/ViewState.h"
#include "lucent/viewer/ViewerApp.h"

namespace lucent::viewer {

using pipelines::SweepAxis;
using pipelines::SweepDirections;
using pipelines::WriteLightSweep;
using pipelines::WriteScreenshot;

namespace {

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

std::string LightText(const Eigen::Vector3d& d) { return fmt::format("{:.6f},{:.6f},{:.6f}", d.x(), d.y(), d.z()); }

}  // namespace

App::App(PointCloud cloud, const pipelines::RenderRequest& request, const ViewerOptions& options,
         const std::function<void(std::string_view)>& log, const std::function<void(std::string_view)>& warn)
    : input_(std::move(cloud)), request_(request), options_(options), log_(log), warn_(warn) {}

App::~App() {
    backend_.reset();  // its GL objects go before the context
    if (window_.imguiReady) {
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    if (window_.handle) glfwDestroyWindow(window_.handle);
    if (window_.glfwReady) glfwTerminate();
}

// ---- Window and preparation

Result<void> App::OpenWindow() {
    if (!glfwInit()) return Fail("no window system (glfwInit failed; no DISPLAY?): use `lucent render`, or `lucent view --headless`");
    window_.glfwReady = true;
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);  // macOS needs it for 4.1 core
    // The image at the requested size with the panel beside it, made smaller (same
    // aspect) where that does not fit the screen's work area (taskbars and docks left
    // out; a margin for the title bar and borders, which the work area still includes).
    int workX = 0, workY = 0, workW = 0, workH = 0;
    if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) glfwGetMonitorWorkarea(monitor, &workX, &workY, &workW, &workH);
    constexpr int kFrameMargin = 16, kTitleMargin = 48;
    int viewW = request_.width, viewH = request_.height;
    if (workW > kPanelWidth + kFrameMargin && workH > kTitleMargin) {
        const double fit = std::min({1.0, double(workW - kFrameMargin - kPanelWidth) / viewW,
                                     double(workH - kTitleMargin) / viewH});
        viewW = std::max(1, int(viewW * fit)), viewH = std::max(1, int(viewH * fit));
    }
    window_.handle = glfwCreateWindow(kPanelWidth + viewW, viewH, "Lucent", nullptr, nullptr);
    if (!window_.handle) return Fail("no OpenGL 3.3 core context for a window: use `lucent render` (CPU) instead");
    if (workW > 0) glfwSetWindowPos(window_.handle, workX + std::max(0, (workW - kPanelWidth - viewW) / 2),
                                    workY + std::max(kTitleMargin / 2, (workH - viewH) / 2));
    glfwMakeContextCurrent(window_.handle);
    glfwSwapInterval(0);  // progressive refinement paces itself
    window_.glRenderer = render_gpu::CurrentRenderer();
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window_.handle, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
    window_.imguiReady = true;
    return {};
}

App::Size App::FramebufferSize() const {
    Size s;
    glfwGetFramebufferSize(window_.handle, &s.width, &s.height);
    return s;
}

App::ViewRegion App::View() const {
    const Size fb = FramebufferSize();
    int windowW = 0, windowH = 0;
    glfwGetWindowSize(window_.handle, &windowW, &windowH);
    const double pixelsPerPoint = windowW > 0 ? double(fb.width) / windowW : 1.0;
    ViewRegion v;
    v.left = std::min(fb.width, int(std::lround(kPanelWidth * pixelsPerPoint)));
    v.width = fb.width - v.left, v.height = fb.height;
    return v;
}

Result<void> App::Prepare(bool keepCamera) {
    const pipelines::JobControl job{warn_, options_.progress, nullptr, log_};
    if (!cloudPrepared_) {  // once: the rebuilds reuse the cleaned cloud and its density estimate
        pipelines::RenderRequest whole = request_;
        whole.clip = {};  // the clip panel cuts the whole cloud, again on every change
        auto cloud = pipelines::PrepareCloud(std::move(input_), whole, job, options_.inputEnds);
        if (!cloud) return Fail(cloud.error());
        cloud_ = std::move(*cloud);
        cloudPrepared_ = true;
        points_.Describe(cloud_, request_);
        clip_.Describe(cloud_.cloud, cloud_.up);
        clip_.Read(request_.clip, cloud_.cloud.origin);
        LUCENT_TRY(ClipWholeCloud());
    }
    auto prepared = pipelines::PrepareRender(clipped_ ? *clipped_ : cloud_, request_, job);
    if (!prepared) return Fail(prepared.error());
    backend_.reset();  // it reads the old buffer
    prepared_ = std::move(*prepared);
    // Rebuilds keep this up and this light (a named one as the direction it resolved to).
    request_.up = prepared_.report.up;
    request_.light = prepared_.report.resolved.light;
    if (!keepCamera) camera_ = prepared_.report.camera;
    if (points_.pointSizeAuto) points_.pointSizePx = float(prepared_.report.pointSizePx);
    auto backend = RenderBackend::Create(useGpu_, prepared_.buffer);
    if (!backend) return Fail(backend.error());
    backend_ = std::move(*backend);
    image_.haveShown = false;
    pick_ = {};
    return {};
}

void App::PointsEdit::Describe(const pipelines::PreparedCloud& cloud, const pipelines::RenderRequest& r) {
    inputPoints.clear();
    for (std::size_t k = 0, begin = 0; k < cloud.inputEnds.size(); begin = cloud.inputEnds[k++])
        inputPoints.push_back(cloud.inputEnds[k] - begin);
    // The table is of the attribute the request names, else of the LAS classes, else of
    // a generated scene's parts.
    classAttribute.clear(), classes.clear();
    for (const std::string& name : {r.opacityBy ? r.opacityBy->attribute : std::string(), std::string("classification"),
                                   std::string("part")}) {
        if (name.empty()) continue;
        auto attribute = pipelines::FindOpacityAttribute(cloud.cloud, name);
        if (!attribute) continue;
        const auto counts = pipelines::CountAttributeValues(**attribute);
        constexpr std::size_t kMaxRows = 64;  // more is not a class attribute a table helps with
        if (counts.size() > kMaxRows) continue;
        classAttribute = name;
        for (const auto& [value, points] : counts) classes.push_back({value, points, 0.5f, false});
        break;
    }
    Read(r);
}

void App::PointsEdit::Read(const pipelines::RenderRequest& r) {
    repeat = r.repeat, opacityOn = bool(r.opacity) || !r.inputOpacity.empty();
    opacity = float(r.opacity.value_or(r.inputOpacity.empty() ? 0.5 : r.inputOpacity[0]));
    pointSizeAuto = !r.pointSizePx;
    if (r.pointSizePx) pointSizePx = float(*r.pointSizePx);
    perInput = r.inputOpacity.size() > 1;
    inputOpacity.assign(inputPoints.size(), opacity);
    for (std::size_t k = 0; perInput && k < inputOpacity.size() && k < r.inputOpacity.size(); ++k)
        inputOpacity[k] = float(r.inputOpacity[k]);
    const bool tableListed = r.opacityBy && r.opacityBy->attribute == classAttribute;
    for (auto& row : classes) {
        row.own = false, row.opacity = opacity;
        if (!tableListed) continue;
        if (const auto it = r.opacityBy->opacity.find(row.value); it != r.opacityBy->opacity.end())
            row.own = true, row.opacity = float(it->second);
    }
}

void App::PointsEdit::Write(pipelines::RenderRequest& r) const {
    r.repeat = repeat;
    r.opacity = opacityOn ? std::optional<double>(opacity) : std::nullopt;
    r.inputOpacity.clear();
    if (opacityOn && perInput && inputOpacity.size() > 1) r.inputOpacity.assign(inputOpacity.begin(), inputOpacity.end());
    if (!classAttribute.empty()) {
        pipelines::OpacityByAttribute by{classAttribute, {}};
        for (const auto& row : classes)
            if (row.own) by.opacity[row.value] = double(row.opacity);
        if (by.opacity.empty()) r.opacityBy.reset();
        else r.opacityBy = std::move(by);
    }
    r.pointSizePx = pointSizeAuto ? std::nullopt : std::optional<double>(pointSizePx);
}

Result<void> App::Rebuild() {
    points_.pending = false;
    points_.Write(request_);
    // Keeping s: derive it from the camera it was derived from; a new point size: from
    // the current camera.
    const camera::Camera sCamera = points_.keepS ? prepared_.report.camera : camera_;
    request_.eye = sCamera.eye, request_.lookAt = sCamera.lookAt, request_.up = sCamera.up;
    request_.fovYDegrees = sCamera.fovYDegrees, request_.orthographic = sCamera.orthographic;
    request_.orthoHeight = sCamera.orthoHeight;
    request_.width = sCamera.width, request_.height = sCamera.height;
    LUCENT_TRY(Prepare(true));
    Note(fmt::format("rebuilt: L_R = {}, {} stored points, {} draws", request_.repeat, prepared_.report.storedSplats,
                     prepared_.report.draws));
    return {};
}

// ---- The frame

spbr::FrameSettings App::FrameWithLight(int width, int height, const Eigen::Vector3d& light) const {
    camera::Camera c = camera_;
    // A larger screenshot keeps the view: the same field of view, more pixels, and the
    // same world-space point size s (so the same opacity).
    c.width = width, c.height = height;
    pipelines::RenderRequest r = request_;
    r.light.direction = light;
    return pipelines::MakeFrameSettings(r, c, prepared_.frame.crossSection);
}

int App::RefineImage(int fw, int fh) {
    const ViewRegion view = View();
    camera_.width = view.width, camera_.height = view.height;
    const spbr::FrameSettings frame = CurrentFrame(view.width, view.height);
    if (!image_.haveShown || frame != image_.shown) {
        backend_->Begin(frame);
        image_.shown = frame;
        image_.haveShown = true;
        image_.framesSinceMove = 0;
    }
    // While moving, a few subsets keep the frame rate up; when still, fill in.
    const double budget = image_.moving || image_.framesSinceMove < 2 ? 0.03 : 0.1;
    const int left = request_.repeat - backend_->SubsetsDone();
    int count = 0;
    if (left > 0) {
        count = std::clamp(int(budget * 1000 / std::max(image_.msPerSubset, 0.01)), 1, left);
        const auto t0 = Clock::now();
        backend_->RenderSubsets(backend_->SubsetsDone(), count);
        image_.msPerSubset = 0.7 * image_.msPerSubset + 0.3 * Seconds(t0, Clock::now()) * 1000 / count;
    }
    ++image_.framesSinceMove;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fw, fh);
    glClearColor(request_.background.x(), request_.background.y(), request_.background.z(), 1);
    glClear(GL_COLOR_BUFFER_BIT);
    backend_->Present(view.left, view.width, view.height, ImGui::GetIO().DisplayFramebufferScale.x);
    return count;
}

// The window as shown, panel included (--auto-screenshot).
Result<void> App::SaveWindowImage(int fw, int fh, int frames) {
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
    return {};
}

// ---- Mouse and light

void App::HandleMouse() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) return;
    const ImVec2 scale = io.DisplayFramebufferScale;
    const ViewRegion view = View();
    const double left = view.left / double(scale.x);  // the view region in screen units
    const double w = view.width / double(scale.x), h = io.DisplaySize.y;
    const double dx = io.MouseDelta.x, dy = io.MouseDelta.y;
    if (io.KeyCtrl && ImGui::IsMouseClicked(0)) {
        PickAt(int(io.MousePos.x * scale.x) - view.left, int(io.MousePos.y * scale.y));
        return;
    }
    if (io.KeyCtrl && io.MouseWheel != 0 && !pick_.result.layers.empty()) {
        const int n = int(pick_.result.layers.size());
        pick_.layer = ((pick_.layer + (io.MouseWheel < 0 ? 1 : -1)) % n + n) % n;
        ApplyPickedLayer();
        return;
    }
    if (ImGui::IsMouseDown(0) && io.KeyShift) {  // the light follows the cursor on a virtual sphere
        const double r = 0.5 * std::min(w, h);
        SetLightFromView(SpherePoint((io.MousePos.x - left - 0.5 * w) / r, -(io.MousePos.y - 0.5 * h) / r));
        image_.moving = true;
        return;
    }
    camera::OrbitController orbit(camera_);
    if (ImGui::IsMouseDown(0) && (dx != 0 || dy != 0)) {  // left drag: orbit
        orbit.Orbit(dx, dy);
        image_.moving = true;
    }
    if ((ImGui::IsMouseDown(1) || ImGui::IsMouseDown(2)) && (dx != 0 || dy != 0)) {  // right or middle: pan
        orbit.Pan(dx, dy, scale.y);
        image_.moving = true;
    }
    if (io.MouseWheel != 0 && !io.KeyCtrl) {  // wheel: zoom
        orbit.Zoom(io.MouseWheel);
        image_.moving = true;
    }
}

Eigen::Vector3d App::LightInView() const {
    if (request_.light.space == shading::LightSpace::View) return lightDir_;
    return camera_.ViewFromWorld() * lightDir_;
}

void App::SetLightFromView(const Eigen::Vector3d& viewDir) {
    const Eigen::Vector3d v = viewDir.normalized();
    lightDir_ = request_.light.space == shading::LightSpace::View ? v : Eigen::Vector3d(camera_.ViewFromWorld().transpose() * v);
}

// Sphere point under (x, y) in [-1, 1]^2, y up: the front hemisphere, rim beyond.
Eigen::Vector3d App::SpherePoint(double x, double y) {
    const double d = x * x + y * y;
    if (d >= 1) return Eigen::Vector3d(x, y, 0).normalized();
    return {x, y, std::sqrt(1 - d)};
}

// ---- Picking

void App::PickAt(int px, int py) {
    const bool again = std::abs(px - pick_.px) <= 3 && std::abs(py - pick_.py) <= 3 && !pick_.result.layers.empty();
    if (again) {  // the same spot: the next layer behind
        pick_.layer = (pick_.layer + 1) % int(pick_.result.layers.size());
    } else {
        const ViewRegion view = View();
        pick_.result = spbr::PickLayers(prepared_.buffer, CurrentFrame(view.width, view.height), px, py);
        if (pick_.result.layers.empty())
            pick_.result = spbr::PickLayers(prepared_.buffer, CurrentFrame(view.width, view.height), px, py, 0, 3);
        pick_.px = px, pick_.py = py;
        pick_.layer = pick_.result.mostContributing;
    }
    if (pick_.layer < 0) {
        Note("pick: no point under the cursor");
        return;
    }
    ApplyPickedLayer();
}

void App::ApplyPickedLayer() {
    const spbr::PickedLayer& layer = pick_.result.layers[std::size_t(pick_.layer)];
    if (layer.normal.norm() == 0) {
        Note("pick: the cloud has no normals there");
        return;
    }
    // World space, so the highlight stays on this surface while the user orbits.
    request_.light.space = shading::LightSpace::World;
    lightDir_ = layer.normal;
    panel_.status = fmt::format(
        "picked layer {} of {} (wins {} of {} subsets) at {:.3f},{:.3f},{:.3f}; light {:.3f},{:.3f},{:.3f} (world)",
        pick_.layer + 1, pick_.result.layers.size(), layer.subsetsWon, request_.repeat, layer.position.x(),
        layer.position.y(), layer.position.z(), layer.normal.x(), layer.normal.y(), layer.normal.z());
}

void App::DrawPickMarker() {
    if (pick_.layer < 0 || pick_.layer >= int(pick_.result.layers.size())) return;
    const spbr::PickedLayer& layer = pick_.result.layers[std::size_t(pick_.layer)];
    const ImGuiIO& io = ImGui::GetIO();
    const ViewRegion view = View();
    const camera::PixelProjection pr =
        camera::MakePixelProjection(CurrentFrame(view.width, view.height).camera, Eigen::Vector3d::Zero());
    auto project = [&](const Eigen::Vector3d& p, ImVec2& out) {
        float px = 0, py = 0;
        if (!pr.Project(p.cast<float>(), px, py)) return false;
        out = ImVec2((float(view.left) + px) / io.DisplayFramebufferScale.x, py / io.DisplayFramebufferScale.y);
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

// ---- Files and the command line

std::string App::Command() const {
    pipelines::RenderRequest r = request_;
    r.light.direction = lightDir_;
    const ViewRegion view = View();
    r.width = view.width, r.height = view.height;
    camera::Camera c = camera_;
    c.width = view.width, c.height = view.height;
    std::string cmd = "lucent render";
    for (const auto& in : options_.inputs) cmd += " ", cmd += in.string();
    // s itself, so the command reproduces the opacity whatever the zoom since it was fixed.
    r.crossSection = prepared_.frame.crossSection;
    return cmd + pipelines::EquivalentOptions(r, c) + " -o view.png";
}

void App::Screenshot(int scale) {
    const ViewRegion view = View();
    const ImageRGB image = backend_->RenderFull(CurrentFrame(view.width * scale, view.height * scale));
    image_.haveShown = false;  // the renderer's targets were resized: start the window image again
    auto path = WriteScreenshot(image, options_.outputDir, Command());
    if (!path) Note(path.error());
    else Note(fmt::format("screenshot {}x{} at L_R = {} -> {}", image.width, image.height, request_.repeat, path->string()));
}

void App::ExportSweep() {
    const ViewRegion view = View();
    const auto lights = SweepDirections(lightDir_, SweepAxis(request_.light.space, camera_.up), sweep_.frames);
    auto files = WriteLightSweep(options_.outputDir, lights, [&](const Eigen::Vector3d& light) {
        return backend_->RenderFull(FrameWithLight(view.width, view.height, light));
    });
    image_.haveShown = false;
    if (!files) Note(files.error());
    else Note(fmt::format("sweep: {} frames at L_R = {} in {}; video: {}", lights.size(), request_.repeat,
                          files->folder.string(), files->video.empty() ? files->ffmpeg : files->video.string()));
}

Result<void> App::SaveViewFile() {
    ViewState v{camera_, request_};
    v.request.light.direction = lightDir_;
    const std::filesystem::path p = options_.outputDir / panel_.viewPath;
    LUCENT_TRY(SaveView(v, p));
    Note("view saved to " + p.string());
    return {};
}

Result<void> App::LoadViewFile() {
    const std::filesystem::path p = options_.outputDir / panel_.viewPath;
    auto v = LoadView(p, ViewState{camera_, request_});
    if (!v) return Fail(v.error());
    const bool reclip = v->request.clip != request_.clip;
    const bool rebuild = v->request.repeat != request_.repeat || v->request.opacity != request_.opacity ||
                         v->request.inputOpacity != request_.inputOpacity || v->request.opacityBy != request_.opacityBy ||
                         v->request.pointSizePx != request_.pointSizePx || v->request.edges != request_.edges;
    const int w = camera_.width, h = camera_.height;  // the window's, not the file's
    camera_ = v->camera;
    camera_.width = w, camera_.height = h;
    request_ = v->request;
    lightDir_ = request_.light.direction;
    points_.Read(request_);
    if (rebuild) points_.pending = true, points_.keepS = false;
    if (reclip) clip_.Read(request_.clip, cloud_.cloud.origin), clip_.pending = true;
    const Eigen::Vector3f& bg = request_.background;
    Note(fmt::format("view loaded from {}: light {} ({} space), background {},{},{}, L_R = {}", p.string(), LightText(lightDir_),
                     request_.light.space == shading::LightSpace::View ? "view" : "world", bg.x(), bg.y(), bg.z(),
                     request_.repeat));
    return {};
}

void App::Note(std::string text) {
    panel_.status = text;
    if (log_) log_(text);
}

// ---- Test actions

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

Result<void> App::RunAutoActions() {
    const ViewRegion view = View();
    for (const std::string& action : options_.autoActions) {
        if (action == "pick") {
            PickAt(view.width / 2, view.height / 2);
            if (pick_.layer < 0) return Fail("auto pick: no point at the view's centre");
        } else if (action == "screenshot" || action == "screenshot:1") {
            Screenshot(action == "screenshot" ? 2 : 1);  // :1 at the view's own size, as "copy as command" renders
        } else if (action.rfind("zoom:", 0) == 0) {  // zoom:STEPS, as that many wheel steps
            double steps = 0;
            const std::string text = action.substr(5);
            const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), steps);
            if (ec != std::errc() || end != text.data() + text.size()) return Fail("auto zoom: expected zoom:STEPS, got " + action);
            camera::OrbitController(camera_).Zoom(steps);
        } else if (action == "sweep") {
            sweep_.frames = 4;
            ExportSweep();
        } else if (action == "save-view") {
            LUCENT_TRY(SaveViewFile());
        } else if (action == "load-view") {
            LUCENT_TRY(LoadViewFile());
            // Now, as the next frame would: the actions after this one see the loaded view.
            if (points_.pending) LUCENT_TRY(Rebuild());
        } else if (action == "copy-command") {
            Note(Command());
        } else if (action.rfind("highlight:", 0) == 0) {  // highlight:LABEL, a row of the Highlight list
            if (!cloud_.orientations) return Fail("highlight: the scan has no orientations (no normals)");
            const std::string label = action.substr(10);
            bool found = false;
            for (const HighlightRow& row : HighlightRows(*cloud_.orientations))
                if (row.label == label && !found) Highlight(row), found = true;
            if (!found) return Fail("highlight: no row '" + label + "' in the Highlight list");
        } else if (action == "slab-storey") {
            StoreySlab();
            ApplyClipEdit();
            if (points_.pending) LUCENT_TRY(Rebuild());
        } else if (action.rfind("clip-", 0) == 0 || action.rfind("section:", 0) == 0 || action.rfind("edges", 0) == 0) {
            LUCENT_TRY(ClipAction(action));
            if (points_.pending) LUCENT_TRY(Rebuild());
        } else if (action == "timing") {
            timing_ = {};
            timing_.framesLeft = Timing::kFrames;
        } else {
            return Fail("unknown auto action '" + action + "'");
        }
    }
    image_.haveShown = false;  // render the window image again after the actions
    return {};
}

// ---- The loop

Result<void> App::Run() {
    LUCENT_TRY(OpenWindow());
    useGpu_ = options_.backend == Backend::Gpu ||
              (options_.backend == Backend::Auto && !render_gpu::IsSoftwareRenderer(window_.glRenderer));
    if (options_.backend == Backend::Gpu && epoxy_gl_version() < 33)
        return Fail("the window's OpenGL is older than 3.3: use --backend cpu or `lucent render`");
    if (!options_.viewFile.empty()) {
        ViewState defaults;
        defaults.request = request_;
        auto v = LoadView(options_.viewFile, defaults);
        if (!v) return Fail(v.error());
        request_ = v->request;
    }
    points_.Read(request_);
    // The first view is framed for the part of the window the panel leaves free.
    const ViewRegion view = View();
    if (view.width > 0 && view.height > 0) request_.width = view.width, request_.height = view.height;
    LUCENT_TRY(Prepare(false));
    lightDir_ = request_.light.direction;
    int frames = 0;
    bool autoActionsDone = false;
    Clock::time_point lastFrame = Clock::now();
    while (!glfwWindowShouldClose(window_.handle)) {
        const bool converged = image_.haveShown && backend_->SubsetsDone() >= request_.repeat && !sweep_.live;
        if (converged && options_.autoFrames == 0) glfwWaitEventsTimeout(0.25);  // idle: no busy loop
        else glfwPollEvents();
        const auto now = Clock::now();
        const double dt = Seconds(lastFrame, now);
        lastFrame = now;

        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        image_.moving = false;
        HandleMouse();
        if (timing_.framesLeft > 0) {  // as a user dragging would
            camera::OrbitController(camera_).SteadyOrbitStep();
            image_.moving = true;
        }
        if (sweep_.live) {
            lightDir_ = Eigen::AngleAxisd(sweep_.degreesPerSecond * std::numbers::pi / 180 * dt,
                                          SweepAxis(request_.light.space, camera_.up)) *
                        lightDir_;
            image_.moving = true;
        }
        Panel();
        if (clip_.pending) ApplyClipEdit();
        if (points_.pending) LUCENT_TRY(Rebuild());

        const Size fb = FramebufferSize();
        const int subsetsThisFrame = fb.width > 0 && fb.height > 0 ? RefineImage(fb.width, fb.height) : 0;
        DrawPickMarker();
        ImGui::Render();
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        ++frames;
        if (timing_.Running()) TimingStep(dt, subsetsThisFrame);
        const bool autoConverged = options_.autoFrames > 0 && frames >= options_.autoFrames &&
                                   backend_->SubsetsDone() >= request_.repeat && !timing_.Running();
        if (autoConverged && !autoActionsDone) {
            autoActionsDone = true;
            LUCENT_TRY(RunAutoActions());
        } else if (autoConverged) {
            LUCENT_TRY(SaveWindowImage(fb.width, fb.height, frames));
            glfwSetWindowShouldClose(window_.handle, GLFW_TRUE);
        }
        glfwSwapBuffers(window_.handle);
    }
    return {};
}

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
