#pragma once
// From a point cloud and the options of `lucent render` to an image: the whole SPBR
// pipeline (camera framing, point cross-section, opacity control, subset ordering,
// rendering), shared by the CLI and the viewer's headless mode.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lucent/camera/Camera.h"
#include "lucent/core/Colourize.h"
#include "lucent/core/Image.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/shading/Light.h"

namespace lucent::pipelines {

// The options of `lucent render`, by the same names. Unset optionals take the defaults
// derived from the cloud (framing, ortho height).
struct RenderRequest {
    int width = 1024, height = 1024;
    int repeat = 100;                                  // L_R
    Eigen::Vector3f background{0, 0, 0};
    float kd = 0.7f, ka = 0.3f;
    std::string light;  // x,y,z or a preset of lightSpace; empty: "front" (view) or "top" (world)
    shading::LightSpace lightSpace = shading::LightSpace::View;
    std::optional<Eigen::Vector3d> eye, lookAt;
    Eigen::Vector3d up{0, 0, 1};
    double fovYDegrees = 45;
    bool orthographic = false;
    std::optional<double> orthoHeight;
    std::optional<double> opacity;                     // target surface opacity (Eq. 1)
    double pointSizePx = 1;                            // side at the look-at distance
    bool shading = true;
    std::optional<ColourMode> colour;                  // unset: rgb if present, else intensity, else grey
    std::uint64_t seed = 1;
    int threads = 0;
};

// Checks ranges (sizes, L_R, k_d, k_a, fov, ...); errors name the option.
Result<void> Validate(const RenderRequest& request);

// The camera the request asks for: FrameBounds over the bounds of the bulk of the
// cloud (0.1% of stray points per axis and side left out), with each given option
// replacing its default.
camera::Camera ResolveCamera(const RenderRequest& request, const PointCloud& cloud);

struct RenderReport {
    camera::Camera camera;
    Eigen::Vector3d lightWorld;
    double crossSection = 0;          // s, world units squared
    std::size_t points = 0;           // input points
    std::size_t storedSplats = 0;     // points kept (multiplicity > 0)
    std::size_t draws = 0;            // point draws over all subsets
    double meanMultiplicity = 1;
    bool estimatedNormals = false;
    ColourMode colour = ColourMode::Rgb;  // what the points were coloured by    // the cloud had none: Step 1 ran first
    std::size_t bufferBytes = 0;
    double secondsPrepare = 0, secondsRender = 0;
};

struct RenderResult {
    ImageRGB image;
    RenderReport report;
};

// The light of the request (its text or the default preset of its space).
shading::Light RequestLight(const RenderRequest& request);

// The per-frame settings of the request for `camera`: shading with the light turned
// into world space for that camera, seed, threads, and the fixed cross-section s.
spbr::FrameSettings MakeFrameSettings(const RenderRequest& request, const camera::Camera& camera,
                                            double crossSection);

// Everything a renderer (CPU or GPU) needs for a request: the subset-ordered splats with
// the opacity-control multiplicities, and the frame settings of the request's camera.
// The cross-section s is fixed here, from the request's camera, so a viewer that then
// moves the camera keeps the opacity (Eq. 1 depends on s, not on the zoom).
struct PreparedRender {
    spbr::SplatBuffer buffer;
    spbr::FrameSettings frame;
    RenderReport report;  // camera, light, s, counts, buffer size, secondsPrepare
};

// The one preparation path shared by `lucent render`, the viewer and headless mode.
// Cleans the cloud in place first (drops non-finite points; estimates normals when
// shading needs them and it has none), so a caller that keeps it (the viewer, to rebuild
// after a change of L_R or opacity) does that work once. `areaPerPoint`, when given,
// caches the density estimate of --opacity across calls on the same cleaned cloud: it is
// reused when it holds one value per point and filled otherwise (the estimate does not
// depend on L_R, opacity or point size, and is most of the preparation's time).
Result<PreparedRender> PrepareRender(PointCloud& cloud, const RenderRequest& request,
                                     const std::function<void(std::string_view)>& warn = {},
                                     const ProgressFn& progress = {}, std::vector<float>* areaPerPoint = nullptr);

// Renders the cloud. `warn` receives non-fatal notes (e.g. "no normals: unshaded").
// The cloud is taken by value so a caller that moves it in lets the pipeline free it
// once the renderer's own buffer is built (peak memory: cloud + buffer, not more).
Result<RenderResult> RenderCloud(PointCloud cloud, const RenderRequest& request,
                                 const std::function<void(std::string_view)>& warn = {},
                                 const ProgressFn& progress = {});

// Key/value pairs describing a finished render, stored in the PNG's text chunks.
std::vector<std::pair<std::string, std::string>> DescribeRender(const RenderRequest& request,
                                                                const RenderReport& report);

// The `lucent render` options that reproduce the request's view exactly (camera made
// explicit), e.g. for the viewer's "copy as command".
std::string EquivalentOptions(const RenderRequest& request, const camera::Camera& camera);

}  // namespace lucent::pipelines
