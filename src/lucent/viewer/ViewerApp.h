#pragma once
// Inside lucent_viewer only: the window's state, one small struct per part. Viewer.cpp
// holds the window, the frame loop and the actions; ViewerPanel.cpp the ImGui panel.
#include <chrono>
#include <functional>
#include <optional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "lucent/camera/Camera.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/spbr/FrameSettings.h"
#include "lucent/spbr/Picking.h"
#include "lucent/viewer/HighlightList.h"
#include "lucent/viewer/RenderBackend.h"
#include "lucent/viewer/Viewer.h"

struct GLFWwindow;

namespace lucent::viewer {

class App {
public:
    App(PointCloud cloud, const pipelines::RenderRequest& request, const ViewerOptions& options,
        const std::function<void(std::string_view)>& log, const std::function<void(std::string_view)>& warn);
    ~App();
    Result<void> Run();

private:
    using Clock = std::chrono::steady_clock;

    struct Window {
        GLFWwindow* handle = nullptr;
        bool glfwReady = false, imguiReady = false;
        std::string glRenderer;  // GL_RENDERER: shown, and "auto" picks the back end by it
    };
    struct Size {
        int width = 0, height = 0;
    };
    // The panel is a strip at the window's left, and the image fills the rest, so the
    // first view (framed for that part) is not hidden behind it. Screen coordinates.
    static constexpr int kPanelWidth = 340;
    // The image's part of the framebuffer: x from `left`, full height.
    struct ViewRegion {
        int left = 0, width = 0, height = 0;
    };
    // The progressive image in the window and the frame budget that refines it.
    struct Refinement {
        spbr::FrameSettings shown;  // what the back end's image is of
        bool haveShown = false;     // false: start the image again next frame
        double msPerSubset = 5;     // measured: how many subsets fit in a frame's budget
        bool moving = false;        // the view changes this frame: a small budget
        int framesSinceMove = 0;
    };
    // The panel's points settings; a change needs a new splat buffer.
    struct PointsEdit {
        int repeat = 100;
        bool opacityOn = true;
        float opacity = 0.5f;
        float pointSizePx = 1;       // shown: under auto, the side the last build chose
        bool pointSizeAuto = true;   // rebuilds choose the side again (as --point-size auto)
        bool pending = false;  // rebuild before the next frame
        bool keepS = true;     // L_R, opacity: keep s; point size: derive s anew
        // One slider per input when there are several; used once one is moved (or the
        // request had them), else every input follows `opacity`.
        std::vector<std::size_t> inputPoints;
        std::vector<float> inputOpacity;
        bool perInput = false;
        // One slider per value of the class attribute present in the cloud (0 hides);
        // a value is listed in opacity_by once its slider is moved ("own").
        struct ClassRow {
            std::int64_t value = 0;
            std::size_t points = 0;
            float opacity = 0.5f;
            bool own = false;
        };
        std::string classAttribute;  // empty: no table
        std::vector<ClassRow> classes;
        // The inputs and class values of `cloud` (once, after it is prepared).
        void Describe(const pipelines::PreparedCloud& cloud, const pipelines::RenderRequest& r);
        void Read(const pipelines::RenderRequest& r);
        void Write(pipelines::RenderRequest& r) const;
    };
    // The Clip panel (ClipPanel.cpp): one box, one section plane and one slab, edited in
    // offsets from the cloud's origin (float sliders keep their precision there) and
    // turned into a world-frame ClipRegion; clips of the request beyond the first of each
    // kind are kept as they are. A change derives the clipped cloud from the whole one.
    struct ClipEdit {
        bool boxOn = false, sectionOn = false, slabOn = false, invert = false;
        Eigen::Vector3f boxMin = Eigen::Vector3f::Zero(), boxMax = Eigen::Vector3f::Zero();
        Eigen::Vector3f sectionNormal = Eigen::Vector3f::UnitX();
        float sectionOffset = 0;  // n.(p - origin)
        Eigen::Vector3f slabNormal = Eigen::Vector3f::UnitZ();
        float slabOffset = 0, slabThickness = 1;
        pipelines::ClipRegion extra;  // the request's further boxes, slabs and sections
        Bounds bounds;                // of the whole cloud: the sliders' ranges
        bool pending = false;         // derive the clipped cloud before the next frame
        // The whole cloud's bounds and a first box, section and slab spanning it.
        void Describe(const PointCloud& whole, const Eigen::Vector3d& up);
        void Read(const pipelines::ClipRegion& clip, const Eigen::Vector3d& origin);
        pipelines::ClipRegion Region(const Eigen::Vector3d& origin) const;
        // The range of n.(p - origin) over the bounds' corners.
        std::pair<float, float> OffsetRange(const Eigen::Vector3f& normal) const;
    };
    struct LightSweep {
        bool live = false;  // turning in the window
        float degreesPerSecond = 45;
        int frames = 72;  // exported
    };
    struct Pick {
        spbr::PickResult result;
        int layer = -1;             // shown and lit; -1: none
        int px = -1000, py = -1000; // where, to tell a click again on the same spot
    };
    struct PanelState {
        int screenshotScale = 1;  // index: 1 is 2x
        char viewPath[512] = "view.json";
        std::string status;  // the last note
    };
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
    };

    // Window, preparation, the frame (Viewer.cpp).
    Result<void> OpenWindow();
    Result<void> Prepare(bool keepCamera);
    Result<void> Rebuild();  // for the panel's points settings
    Result<void> ClipWholeCloud();  // clipped_ from cloud_ for request_.clip (reset when none)
    void ApplyClipEdit();           // the Clip panel's region: clipped anew, then rebuilt; errors are notes
    const pipelines::PreparedCloud& Shown() const { return clipped_ ? *clipped_ : cloud_; }
    Size FramebufferSize() const;
    ViewRegion View() const;
    spbr::FrameSettings CurrentFrame(int width, int height) const { return FrameWithLight(width, height, lightDir_); }
    spbr::FrameSettings FrameWithLight(int width, int height, const Eigen::Vector3d& light) const;
    int RefineImage(int fw, int fh);  // returns the subsets drawn
    Result<void> SaveWindowImage(int fw, int fh, int frames);
    void HandleMouse();
    // Light: lightDir_ is in request_.light.space; the widgets work in view space.
    void SetLightFromView(const Eigen::Vector3d& viewDir);
    Eigen::Vector3d LightInView() const;
    static Eigen::Vector3d SpherePoint(double x, double y);
    void PickAt(int px, int py);  // pixel in the view region
    void ApplyPickedLayer();
    void DrawPickMarker();
    // Files and the command line.
    void Screenshot(int scale);
    void ExportSweep();
    Result<void> SaveViewFile();  // "save view" and the save-view action
    Result<void> LoadViewFile();  // "load view" and the load-view action
    std::string Command() const;
    void Note(std::string text);
    void TimingStep(double frameSeconds, int subsetsThisFrame);
    Result<void> RunAutoActions();
    // The panel (ViewerPanel.cpp).
    void Panel();
    void LightWidget();
    void HighlightPanel();
    void ClipPanel();
    void EdgesWidgets();  // in the Points panel
    void StoreySlab();    // "slab = this storey"; also the slab-storey action
    Result<void> ClipAction(std::string_view action);  // clip-box:..., section:..., clip-slab:..., clip-invert
    void Highlight(const HighlightRow& row);  // sets the light; also the highlight:NAME action

    PointCloud input_;                  // the cloud as read, until the first Prepare cleans it into cloud_
    pipelines::PreparedCloud cloud_;    // cleaned once, with its density estimate, kept across rebuilds (never clipped)
    std::optional<pipelines::PreparedCloud> clipped_;  // the points request_.clip keeps, when it is active
    bool cloudPrepared_ = false;
    pipelines::RenderRequest request_;  // the current parameters (light as x,y,z text)
    ViewerOptions options_;
    std::function<void(std::string_view)> log_, warn_;

    Window window_;
    bool useGpu_ = true;
    pipelines::PreparedRender prepared_;
    std::unique_ptr<RenderBackend> backend_;
    camera::Camera camera_;
    Eigen::Vector3d lightDir_{0, 0, 1};
    Refinement image_;
    PointsEdit points_;
    ClipEdit clip_;
    LightSweep sweep_;
    Pick pick_;
    PanelState panel_;
    Timing timing_;
};

}  // namespace lucent::viewer
