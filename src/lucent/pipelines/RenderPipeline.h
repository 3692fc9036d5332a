#pragma once
// From a point cloud and a render request to an image: the whole SPBR pipeline (camera
// framing, point cross-section, opacity control, subset ordering, rendering on the CPU
// or the GPU), the one path behind `lucent render`, `lucent view` (window and
// --headless) and every library caller.
//
// Errors name the request's field in snake_case ("opacity: must lie in (0, 1), got 2"),
// the names the Python bindings use as keywords; the CLI maps them to its flags.
// Stable API: RenderRequest, Validate, JobControl, RenderCloud, PrepareCloud, PrepareRender, MakeRenderer and their results.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lucent/analysis/Orientations.h"
#include "lucent/camera/Camera.h"
#include "lucent/core/Cancel.h"
#include "lucent/core/Colourize.h"
#include "lucent/core/Image.h"
#include "lucent/core/LargeVector.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/figures/LinearUnit.h"
#include "lucent/figures/MapScale.h"
#include "lucent/figures/NamedViews.h"
#include "lucent/pipelines/Clipping.h"
#include "lucent/pipelines/OpacityGroups.h"
#include "lucent/pipelines/PhotoBackground.h"
#include "lucent/shading/Light.h"
#include "lucent/spbr/EdgeHighlight.h"
#include "lucent/spbr/FrameSettings.h"
#include "lucent/spbr/ProgressiveRenderer.h"
#include "lucent/spbr/SplatBuffer.h"

namespace lucent::pipelines {

enum class Backend { Cpu, Gpu };  // Gpu: OpenGL 3.3 through a headless EGL context

// Where the world up comes from when RenderRequest::up is not given
// (analysis/UpDirection.h has the rule that reads it from the data, and the conventions):
//   Default  from the data when the normals are at hand (in the file, or estimated for
//            shading), else the file's convention: no normal pass just to find up
//   Auto     from the data, estimating normals for it if need be (`--up auto`)
enum class UpRule { Default, Auto };

// Everything a render depends on, with the defaults of `lucent render`. Unset optionals
// take defaults derived from the cloud (framing, ortho height).
struct RenderRequest {
    int width = 1024, height = 1024;
    int repeat = 100;                                  // L_R
    Eigen::Vector3f background{0, 0, 0};
    float kd = 0.7f, ka = 0.3f;
    shading::Light light;                              // front, in view space
    std::optional<Eigen::Vector3d> eye, lookAt;
    std::optional<Eigen::Vector3d> up;                 // given: always wins
    UpRule upRule = UpRule::Default;                   // ... else this
    double fovYDegrees = 45;
    bool orthographic = false;
    std::optional<double> orthoHeight;
    // Orthographic figures at a known scale, in place of ortho_height (figures/MapScale.h):
    // a print at 1:scale and dpi (300 when not given), or metres_per_pixel; the unit is
    // the CRS's (metres when it names none). dpi also goes into the PNG (pHYs).
    std::optional<double> scale, dpi, metresPerPixel;
    std::optional<figures::NamedView> viewFrom;        // a plan or an elevation square to the walls
    bool scaleBar = false;                             // draw a scale bar (and north arrow if the CRS is known)
    std::optional<double> opacity = 0.25;              // target surface opacity (Eq. 1); unset: natural density
    // One target per input, in order (e.g. a building scan at 0.1 and the statue inside
    // it at 0.8), in place of `opacity`; one value is for every input; empty: `opacity`.
    std::vector<double> inputOpacity;
    std::optional<OpacityByAttribute> opacityBy;       // per class, over the targets above
    std::optional<double> pointSizePx;                 // side at the look-at distance; unset: auto (see PrepareRender)
    // s itself (world units squared), in place of the one point_size gives: fixes the
    // opacity of a video's frames or of a view copied from the viewer after a zoom.
    std::optional<double> crossSection;
    bool shading = true;
    std::optional<ColourMode> colour;                  // unset: rgb unless constant, else intensity unless constant, else grey
    std::uint64_t seed = 1;
    int threads = 0;
    Backend backend = Backend::Cpu;
    ClipRegion clip;                                   // clip_box, clip_slab, section, clip_invert (Clipping.h)
    spbr::EdgeHighlight edges;                         // edges, edge_strength, edge_threshold, edge_color
    // A photo behind the model, Eq. 6 with C_bg per pixel (PhotoBackground.h); CPU only.
    std::filesystem::path bgImage;                     // empty: `background` everywhere
    BackgroundFit bgFit = BackgroundFit::Cover;
    double bgDim = 0;                                  // in [0, 1]: C_bg = (1 - bg_dim) x photo
    // A print rendered in tiles of tile_size^2 pixels and streamed to a PNG (TiledPrint.h),
    // which lifts the one-image pixel cap; s is then sized on the preview (PreviewCamera).
    std::optional<int> tileSize;
};

// The largest image rendered in one piece (its sums take 16 bytes per pixel: 4 GiB).
inline constexpr std::int64_t kMaxUntiledPixels = std::int64_t(1) << 28;

// The camera a tiled print sizes its points on, so that it is as opaque as its preview:
// the same view with the longer side at most 1024 pixels (`lucent render`'s default
// size; smaller images are their own preview). Untiled requests: the camera itself.
camera::Camera PreviewCamera(const RenderRequest& request, const camera::Camera& camera);

// Checks ranges (sizes, L_R, k_d, k_a, fov, ...); errors name the field.
Result<void> Validate(const RenderRequest& request);
// Whether the render reads normals (shading, the up read from the data, a scene-named
// light or a named view): a cloud without them gets them estimated first.
bool RenderReadsNormals(const RenderRequest& request);

// inputOpacity holds one value for all inputs or one per input ("opacity: ..." if not).
Result<void> ValidateInputCount(const RenderRequest& request, std::size_t inputs);

// What a long job reports to and listens to: notes, progress, a request to stop.
struct JobControl {
    std::function<void(std::string_view)> warn;
    ProgressFn progress;
    const CancelToken* cancel = nullptr;
    std::function<void(std::string_view)> note;  // what was chosen ("up +Y (auto: ...)"), not a problem
    void Warn(std::string_view text) const { if (warn) warn(text); }
    void Note(std::string_view text) const { if (note) note(text); }
};

// The default framing's sample of points: ids HashIndex(0x5eed, k) % n for k < 200000
// (all ids when n <= 200000), a function of the point count and the global
// ids only, so parts of a cloud can each contribute the samples they hold.
std::vector<std::uint64_t> FramingSampleIds(std::uint64_t pointCount);

// The camera the request asks for: FrameBounds over the bounds of the bulk of the
// cloud (0.1% of stray points per axis and side left out), with each given option
// replacing its default. A cloud with no extent (one point, or points that coincide)
// is framed as a cube of side 1 world unit centred on it.
// A named view (view_from) frames the same bounds from its direction, square to the
// walls of `orientations` (figures/NamedViews.h).
camera::Camera ResolveCamera(const RenderRequest& request, const PointCloud& cloud,
                             const analysis::SceneOrientations* orientations = nullptr);

// The same from the framing bounds (offsets from `origin`), for a cloud seen in parts:
// ComputeBounds of a cloud of fewer than kFramingSampleMinimum points, else
// FramingBoundsOfSample of the x, y and z of the points FramingSampleIds names.
inline constexpr std::size_t kFramingSampleMinimum = 1000;
Bounds FramingBoundsOfSample(std::array<std::vector<float>, 3> axis);
camera::Camera ResolveCamera(const RenderRequest& request, Bounds framing, const Eigen::Vector3d& origin,
                             const analysis::SceneOrientations* orientations = nullptr);

// The cloud as the renderer reads it, made once from the caller's cloud (which it
// consumes): points with non-finite coordinates dropped (the index of a point after
// that is its global id), normals estimated (Step 1) when shading, the up rule or a
// named light needs them and the cloud has none, the up decided (and the orientations
// analysed when up or the light is read from the data), colours chosen by the request's
// colour mode (height along that up).
//
// `inputEnds` says where each input of several ends in the cloud (see Scene): input k
// holds the points from inputEnds[k - 1] (or 0) to before inputEnds[k]; empty: one input.
struct PreparedCloud {
    PointCloud cloud;
    ColourMode colour = ColourMode::Rgb;
    std::size_t droppedPoints = 0;
    bool estimatedNormals = false;
    Eigen::Vector3d up{0, 0, 1};
    std::optional<analysis::SceneOrientations> orientations;
    std::vector<std::size_t> inputEnds;  // as given, less the points dropped
    LargeVector<float> areaPerPoint;     // the density estimate for opacity control, once computed
    // The groups of points (of one target opacity) it was estimated within, each as
    // (points, sum of Mix64 of their global ids); every point: (Size(), 0).
    std::vector<std::pair<std::size_t, std::uint64_t>> areaGroups;
    // After a clip (RenderRequest::clip): the global id of each point kept, ascending;
    // empty: point i has id i. The points removed are gone from `cloud`.
    std::vector<std::uint64_t> globalIds;
    std::size_t clippedPoints = 0;       // removed by the clip
};
Result<PreparedCloud> PrepareCloud(PointCloud cloud, const RenderRequest& request, const JobControl& job = {},
                                   std::vector<std::size_t> inputEnds = {});

// The viewer's clip: the points of `full` (prepared without a clip) that `clip` keeps,
// with their global ids, up, orientations and colours; normals Lucent estimated (and the
// curvature) are estimated again on the kept points, as PrepareCloud with the clip would.
// Costs a copy of the kept points.
Result<PreparedCloud> ClipPreparedCloud(const PreparedCloud& full, const ClipRegion& clip, int threads,
                                        const JobControl& job = {});

// A scene-named light (request.light.sceneName) turned into its world direction for
// `camera`, from the cloud's up and orientations.
Result<void> ResolveNamedLight(const PreparedCloud& prepared, const camera::Camera& camera, shading::Light& light);

struct RenderReport {
    camera::Camera camera;
    Eigen::Vector3d up{0, 0, 1};      // the world up used
    Eigen::Vector3d lightWorld;
    RenderRequest resolved;           // the request with up and a named light made explicit
    double crossSection = 0;          // s, world units squared
    double pointSizePx = 1;           // the side s came from, at the look-at distance (auto resolved)
    std::size_t points = 0;           // input points (finite)
    std::size_t storedSplats = 0;     // points kept (multiplicity > 0)
    std::size_t clippedPoints = 0;    // removed by the clip
    std::size_t edgePoints = 0;       // with an edge weight > 0 (RenderRequest::edges)
    std::size_t draws = 0;            // point draws over all subsets
    double meanMultiplicity = 1;
    bool estimatedNormals = false;    // the cloud had none: Step 1 ran first
    figures::LinearUnit unit;         // of the cloud's coordinates
    bool crsKnown = false;            // the cloud has a CRS (so +Y is grid north)
    ColourMode colour = ColourMode::Rgb;  // what the points were coloured by
    std::size_t bufferBytes = 0;
    double secondsPrepare = 0, secondsRender = 0;
    std::string renderer;             // "cpu" or the GL renderer's name
};

// A report begun for `request`: the request as it will be rendered (up made explicit,
// a map scale or metres per pixel turned into the ortho height in the cloud's unit),
// the unit and whether the CRS is known. Notes when a scale falls back to metres.
RenderReport StartReport(const RenderRequest& request, const Eigen::Vector3d& up, const CoordinateSystem& crs,
                         const JobControl& job);

// The scale of a render's orthographic camera (dpi from the request), for the PNG's
// text, the world file and the scale bar.
figures::MapScale MapScaleOf(const RenderRequest& request, const RenderReport& report);

// What a figure draws over the rendered image: the scale bar and north arrow (scale_bar).
// With a window, `image` is that part of the request's image (a tile of a print).
void DrawOverlays(ImageRGB& image, const RenderRequest& request, const RenderReport& report,
                  const spbr::PixelWindow& window = {});

// The per-frame settings of the request for `camera`: shading with the light turned
// into world space for that camera, seed, threads, and the fixed cross-section s.
spbr::FrameSettings MakeFrameSettings(const RenderRequest& request, const camera::Camera& camera, double crossSection);

// Everything a renderer (CPU or GPU) needs for a request: the subset-ordered splats with
// the opacity-control multiplicities, and the frame settings of the request's camera.
// The cross-section s is fixed here, from the request's camera, so a viewer that then
// moves the camera keeps the opacity (Eq. 1 depends on s, not on the zoom).
struct PreparedRender {
    spbr::SplatBuffer buffer;
    spbr::FrameSettings frame;
    RenderReport report;  // camera, light, s, counts, buffer size, secondsPrepare
};

// A share of a render split by subset (across MPI ranks, or in groups): only the points
// drawn in subsets [begin, end) of [0, L_R) go into the buffer. Each share's integer sums
// (spbr/SubsetSums.h) add up to the whole image bit for bit (pipelines/SubsetShares.h).
// end <= 0: every subset, the whole render.
struct SubsetShare {
    int begin = 0, end = 0;
};

// Builds the buffer for a request from a prepared cloud, whose points it does not
// change (the request's up rule and a named light are resolved with the cloud's up and
// orientations, see RenderReport::resolved); it fills cloud.areaPerPoint the first time opacity control needs it and reuses
// it after (the estimate does not depend on L_R, opacity or point size, and is most of
// the preparation's time), so a viewer rebuilding after such a change does not redo it.
// With targets per input or class, each group of one target is estimated among its own
// points, and again only when its points change (see OpacityGroups.h).
// An unset point size is chosen here (spbr::ChoosePointSize over that estimate, 1 without
// opacity control) and said in one note through job.warn.
// `share`: the subsets whose points the buffer holds (every subset by default); the
// report's storedSplats, draws and bufferBytes are then the share's.
Result<PreparedRender> PrepareRender(PreparedCloud& cloud, const RenderRequest& request, const JobControl& job = {},
                                     SubsetShare share = {});

// The frame settings of another view of a prepared render, without preparing again (a
// light sweep, an orbit, a Python caller changing the light): `request`'s light (a named
// one resolved with the prepared cloud's up and orientations for `camera`), k_d, k_a,
// background, shading on or off and threads, for `camera`; the seed and the fixed
// cross-section s stay the prepared ones, so the opacity is the one prepared. Checks the
// request as Validate does.
Result<spbr::FrameSettings> FrameFor(const PreparedCloud& cloud, const PreparedRender& prepared,
                                     const RenderRequest& request, const camera::Camera& camera);

// A progressive renderer of the request's back end over `buffer` (which must outlive
// it). Gpu needs a current GL 3.3 context (see RenderCloud) or fails. The thread count
// comes with each frame's settings.
Result<std::unique_ptr<spbr::ProgressiveRenderer>> MakeRenderer(Backend backend, const spbr::SplatBuffer& buffer);

struct RenderResult {
    ImageRGB image;
    RenderReport report;
};

// The whole job: PrepareCloud, PrepareRender, every subset on the request's back end
// (Gpu: in the caller's current EGL context, or a headless one it creates), the image. The cloud is taken by value
// so a caller that moves it in lets the pipeline free it once the buffer is built (peak
// memory: cloud + buffer, not more). inputEnds: as in PrepareCloud.
Result<RenderResult> RenderCloud(PointCloud cloud, const RenderRequest& request, const JobControl& job = {},
                                 std::vector<std::size_t> inputEnds = {});

// Key/value pairs describing a finished render, stored in the PNG's text chunks.
std::vector<std::pair<std::string, std::string>> DescribeRender(const RenderRequest& request,
                                                                const RenderReport& report);

// The `lucent render` options that reproduce the request's view exactly (camera made
// explicit), e.g. for the viewer's "copy as command". An unset point size is written
// `--point-size auto`; DescribeRender writes the size the render used.
std::string EquivalentOptions(const RenderRequest& request, const camera::Camera& camera);

}  // namespace lucent::pipelines
