#include "lucent/pipelines/RenderPipeline.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <fmt/core.h>

#include "lucent/analysis/SceneLights.h"
#include "lucent/figures/ScaleBar.h"
#include "lucent/core/Check.h"
#include "lucent/core/Random.h"
#include "lucent/core/RecycledMemory.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/pipelines/SceneAnalysis.h"
#include "lucent/spbr/OpacityControl.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#ifdef LUCENT_HAVE_GL
#include "lucent/render_gpu/GlRenderer.h"
#include "lucent/render_gpu/HeadlessContext.h"
#endif
#include "lucent/shading/Shading.h"

namespace lucent::pipelines {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string Vec(const Eigen::Vector3d& v) { return fmt::format("{:.9g},{:.9g},{:.9g}", v.x(), v.y(), v.z()); }
std::string Vecf(const Eigen::Vector3f& v) { return fmt::format("{:.6g},{:.6g},{:.6g}", v.x(), v.y(), v.z()); }

Result<void> Cancelled(const JobControl& job) {
    if (IsCancelled(job.cancel)) return Fail("cancelled");
    return {};
}

// The side of the box framed around a cloud with no extent (one point, or all in one
// place), in world units: a metre in most scans, so the point sits amid a readable view.
constexpr double kPointFramingSide = 1.0;

// --point-size auto accepts a side when at most this share of the visible surface area
// stays below the target opacity (the 1%: stray points and the edges of a scan).
constexpr double kAutoShortArea = 0.01;
// A print scale without --dpi: the usual resolution of print.
constexpr double kDefaultPrintDpi = 300;

// A path as one word of a shell command line: as it is when it needs no quoting, else
// in single quotes.
std::string ShellWord(const std::string& text) {
    const bool plain = !text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                               "0123456789_./+-:,@%=") == std::string::npos;
    if (plain) return text;
    std::string quoted = "'";
    for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return quoted + "'";
}

// A tiled print's sides: PNG rows of up to 3 MiB; its tiles: a 8192^2 tile's sums take 1 GiB.
constexpr int kMaxTiledSide = 1 << 20;
constexpr int kMinTile = 16, kMaxTile = 8192;

Result<void> ValidateTiledPrint(const RenderRequest& r) {
    if (*r.tileSize < kMinTile || *r.tileSize > kMaxTile)
        return Fail(fmt::format("tile_size: must lie in [{}, {}], got {}", kMinTile, kMaxTile, *r.tileSize));
    if (r.width < 1 || r.height < 1 || r.width > kMaxTiledSide || r.height > kMaxTiledSide)
        return Fail(fmt::format("size: {}x{} is out of range for a tiled print (each side 1..{})", r.width, r.height,
                                kMaxTiledSide));
    if (r.backend == Backend::Gpu) return Fail("tile_size: tiled prints render on the CPU back end");
    return {};
}

std::string Percent(double fraction) { return fmt::format("{:.2g}%", 100 * fraction); }

// target: "opacity 0.25", or "their target opacity" with one per input or class.
std::string AutoPointSizeNote(const spbr::PointSizeChoice& c, const std::string& target) {
    const auto& ladder = spbr::kPointSizeLadderPx;
    const std::size_t k = std::size_t(std::find(ladder.begin(), ladder.end(), c.pointSizePx) - ladder.begin());
    std::string why;
    if (k == 0) {
        why = fmt::format("points short of {} however many subsets draw them carry {} of the visible area", target,
                          Percent(c.shortAreaFraction[0]));
    } else {
        why = fmt::format("at {} px, points short of {} however many subsets draw them would carry {} of the "
                          "visible area; at {} px {}",
                          ladder[k - 1], target, Percent(c.shortAreaFraction[k - 1]), c.pointSizePx,
                          Percent(c.shortAreaFraction[k]));
    }
    if (!c.reached) why += fmt::format(", above the {} the ladder's largest side aims for", Percent(kAutoShortArea));
    return fmt::format("point size {} px (auto: {}; --point-size to override)", c.pointSizePx, why);
}

// The target of each input: one of inputOpacity per input, or the one for all.
std::vector<std::optional<double>> InputTargets(const RenderRequest& r, std::size_t inputs) {
    if (r.inputOpacity.empty()) return std::vector<std::optional<double>>(inputs, r.opacity);
    if (r.inputOpacity.size() == 1) return std::vector<std::optional<double>>(inputs, r.inputOpacity[0]);
    return {r.inputOpacity.begin(), r.inputOpacity.end()};
}

// Order-free key of a set of global ids: a group whose key is unchanged holds the same
// points, so its cached density estimate still holds.
std::vector<std::uint64_t> IdHashOfGroups(std::span<const std::uint16_t> groupOfPoint, std::size_t groups) {
    std::vector<std::uint64_t> hash(groups, 0);
    for (std::size_t i = 0; i < groupOfPoint.size(); ++i) hash[groupOfPoint[i]] += Mix64(i);
    return hash;
}

// Fills prepared.areaPerPoint where it is not known for the groups' points: each group
// with an opacity estimated among its own points (a group of every point, on the cloud
// itself, as without groups).
Result<void> EstimateAreaOfGroups(PreparedCloud& prepared, const OpacityGroups& groups, const RenderRequest& r,
                                  const JobControl& job) {
    const PointCloud& cloud = prepared.cloud;
    const std::size_t n = cloud.Size();
    LargeVector<float>& area = prepared.areaPerPoint;
    std::vector<std::pair<std::size_t, std::uint64_t>> keys;
    const std::vector<std::uint64_t> hash =
        groups.groupOfPoint.empty() ? std::vector<std::uint64_t>(1, 0) : IdHashOfGroups(groups.groupOfPoint, groups.target.size());
    std::vector<bool> estimate(groups.target.size(), false);
    for (std::size_t g = 0; g < groups.target.size(); ++g) {
        if (!groups.target[g] || *groups.target[g] == 0.0) continue;  // no area needed
        keys.emplace_back(groups.points[g], hash[g]);
        const auto& known = prepared.areaGroups;
        estimate[g] = area.size() != n || std::find(known.begin(), known.end(), keys.back()) == known.end();
    }
    // (One group of every point: the estimate below replaces the whole vector, so a fill
    // here would only touch 4 bytes per point of fresh memory for nothing.)
    if (area.size() != n && !groups.groupOfPoint.empty()) area.assign(n, 0.f);
    prepared.areaGroups.clear();  // until every group is estimated
    for (std::size_t g = 0; g < groups.target.size(); ++g) {
        if (!estimate[g]) continue;
        if (groups.groupOfPoint.empty()) {
            area = spbr::EstimateAreaPerPoint(cloud, 64, r.threads, job.progress, job.cancel);
        } else {
            PointCloud members;  // positions only: all the estimate reads
            members.origin = cloud.origin;
            members.Reserve(groups.points[g]);
            std::vector<std::size_t> ids;
            ids.reserve(groups.points[g]);
            for (std::size_t i = 0; i < n; ++i) {
                if (groups.groupOfPoint[i] != g) continue;
                ids.push_back(i);
                members.x.push_back(cloud.x[i]), members.y.push_back(cloud.y[i]), members.z.push_back(cloud.z[i]);
            }
            const LargeVector<float> own = spbr::EstimateAreaPerPoint(members, 64, r.threads, job.progress, job.cancel);
            for (std::size_t k = 0; k < ids.size(); ++k) area[ids[k]] = own[k];
        }
        LUCENT_TRY(Cancelled(job));
    }
    prepared.areaGroups = std::move(keys);
    return {};
}

// The request's targets grouped (OpacityGroups), with the area per point estimated
// for every group that has an opacity.
struct Targets {
    OpacityGroups groups;
    bool single = true;      // one group of every point (groups.groupOfPoint empty)
    bool needsArea = false;  // some group has an opacity in (0, 1)
    bool noSurface = false;  // ... and none of its points has an area (one point, or all at one place)
};

Result<Targets> TargetsOf(PreparedCloud& prepared, const RenderRequest& r, const JobControl& job) {
    const PointCloud& cloud = prepared.cloud;
    const std::size_t inputs = std::max<std::size_t>(prepared.inputEnds.size(), 1);
    LUCENT_TRY(ValidateInputCount(r, inputs));
    const std::vector<std::optional<double>> inputTarget = InputTargets(r, inputs);
    auto groups = GroupPointsByOpacity(cloud, prepared.inputEnds, inputTarget, r.opacityBy ? &*r.opacityBy : nullptr);
    if (!groups) return Fail(groups.error());
    Targets t;
    t.groups = std::move(*groups);
    t.single = t.groups.groupOfPoint.empty();
    const auto hasOpacity = [](const std::optional<double>& a) { return a && *a > 0.0; };
    t.needsArea = std::any_of(t.groups.target.begin(), t.groups.target.end(), hasOpacity);
    if (!t.needsArea) return t;
    LUCENT_TRY(EstimateAreaOfGroups(prepared, t.groups, r, job));
    const LargeVector<float>& area = prepared.areaPerPoint;
    if (t.single) {
        t.noSurface = std::all_of(area.begin(), area.end(), [](float a) { return !(a > 0); });
    } else {
        t.noSurface = true;
        for (std::size_t i = 0; i < area.size() && t.noSurface; ++i)
            if (hasOpacity(t.groups.target[t.groups.groupOfPoint[i]]) && area[i] > 0) t.noSurface = false;
    }
    return t;
}

// The multiplicity of every point (empty: each drawn once) for the request's targets.
// pointSizeGiven: the side is the user's (under auto the point size note has said how
// much area stays short of the target).
Result<LargeVector<std::uint16_t>> MultiplicitiesOf(const PreparedCloud& prepared, const Targets& t,
                                                  const RenderRequest& r, double crossSection, bool pointSizeGiven,
                                                  const JobControl& job, RenderReport& report) {
    const PointCloud& cloud = prepared.cloud;
    const OpacityGroups& groups = t.groups;
    if (t.single && !groups.target[0]) return LargeVector<std::uint16_t>();
    if (t.single && *groups.target[0] == 0.0) {
        report.meanMultiplicity = 0;
        return LargeVector<std::uint16_t>(cloud.Size(), 0);
    }
    if (t.noSurface) {
        // Drawn once, a point would show in 1 of L_R subsets, nearly black; drawn in
        // every subset it shows at full colour.
        job.Warn(fmt::format("no surface around the points ({} in one place): each is drawn in every subset, opaque",
                             cloud.Size()));
        if (t.single) return LargeVector<std::uint16_t>(cloud.Size(), std::uint16_t(r.repeat));
        LargeVector<std::uint16_t> m(cloud.Size());
        for (std::size_t i = 0; i < m.size(); ++i) {
            const std::optional<double>& target = groups.target[groups.groupOfPoint[i]];
            m[i] = !target ? std::uint16_t(1) : *target == 0.0 ? std::uint16_t(0) : std::uint16_t(r.repeat);
        }
        return m;
    }
    spbr::OpacityOptions o;
    o.crossSection = crossSection, o.repeat = r.repeat, o.seed = r.seed;
    o.ids = prepared.globalIds;
    auto m = [&] {
        const std::span<const float> area = t.needsArea ? std::span<const float>(prepared.areaPerPoint) : std::span<const float>();
        if (!t.single) return spbr::MultiplicitiesForGroups(area, groups.groupOfPoint, groups.target, o);
        o.opacity = *groups.target[0];
        return spbr::MultiplicitiesForOpacity(prepared.areaPerPoint, o);
    }();
    if (!m) return Fail(m.error());
    report.meanMultiplicity = m->mean;
    // m / L_R does not depend on L_R: only a larger point closes such points.
    if (m->capped && pointSizeGiven && t.single)
        job.Warn(fmt::format("{} of {} points would need more than L_R = {} subsets to reach opacity {}, which no L_R "
                             "reaches at this point size: raise the point size (or --point-size auto) for full "
                             "opacity there",
                             m->capped, cloud.Size(), r.repeat, o.opacity));
    else if (m->capped && pointSizeGiven)
        job.Warn(fmt::format("{} of {} points would need more than L_R = {} subsets to reach their target opacity, "
                             "which no L_R reaches at this point size: raise the point size (or --point-size auto) "
                             "for full opacity there",
                             m->capped, cloud.Size(), r.repeat));
    return std::move(m->perPoint);
}

}  // namespace

Result<void> Validate(const RenderRequest& r) {
    if (r.tileSize) {
        LUCENT_TRY(ValidateTiledPrint(r));
    } else if (r.width < 1 || r.height < 1 || r.width > 32768 || r.height > 32768 ||
               std::int64_t(r.width) * r.height > kMaxUntiledPixels) {
        return Fail(fmt::format("size: {}x{} is out of range (each side 1..32768, at most 268M pixels; larger prints "
                                "render in tiles, tile_size)",
                                r.width, r.height));
    }
    if (r.repeat < 1 || r.repeat > 65536) return Fail(fmt::format("repeat: must lie in [1, 65536], got {}", r.repeat));
    LUCENT_TRY(shading::ValidateCoefficients(r.kd, r.ka));
    if (!(r.fovYDegrees > 0 && r.fovYDegrees < 180)) return Fail(fmt::format("fov: must lie in (0, 180), got {}", r.fovYDegrees));
    if (r.orthoHeight && !(*r.orthoHeight > 0)) return Fail(fmt::format("ortho_height: must be positive, got {}", *r.orthoHeight));
    if (r.opacity && !(*r.opacity > 0 && *r.opacity < 1)) return Fail(fmt::format("opacity: must lie in (0, 1), got {}", *r.opacity));
    for (const double a : r.inputOpacity)
        if (!(a > 0 && a < 1)) return Fail(fmt::format("opacity: must lie in (0, 1), got {}", a));
    if (r.opacityBy) LUCENT_TRY(ValidateOpacityBy(*r.opacityBy));
    if (r.pointSizePx && !(*r.pointSizePx > 0 && *r.pointSizePx <= 64))
        return Fail(fmt::format("point_size: must lie in (0, 64], got {}", *r.pointSizePx));
    const int scaleWays = int(r.orthoHeight.has_value()) + int(r.scale.has_value()) + int(r.metresPerPixel.has_value());
    if (scaleWays > 1) return Fail("scale: give one of ortho_height, scale and metres_per_pixel");
    if ((r.scale || r.metresPerPixel) && !r.orthographic)
        return Fail(fmt::format("{}: a map scale needs an orthographic view (ortho)", r.scale ? "scale" : "metres_per_pixel"));
    if (r.scale && !(*r.scale > 0 && std::isfinite(*r.scale))) return Fail(fmt::format("scale: must be 1:N with N > 0, got {}", *r.scale));
    if (r.dpi && !(*r.dpi > 0 && *r.dpi <= 100000)) return Fail(fmt::format("dpi: must lie in (0, 100000], got {}", *r.dpi));
    if (r.metresPerPixel && !(*r.metresPerPixel > 0 && std::isfinite(*r.metresPerPixel)))
        return Fail(fmt::format("metres_per_pixel: must be positive, got {}", *r.metresPerPixel));
    if (r.scaleBar && !r.orthographic) return Fail("scale_bar: needs an orthographic view (ortho), where one length fits the whole image");
    if (r.crossSection && !(*r.crossSection > 0 && std::isfinite(*r.crossSection)))
        return Fail(fmt::format("cross_section: must be a positive area (world units squared), got {}", *r.crossSection));
    if (r.up && (!(r.up->norm() > 0) || !r.up->allFinite())) return Fail("up: must be a non-zero direction");
    if (!(r.light.direction.norm() > 0) || !r.light.direction.allFinite()) return Fail("light: must be a non-zero direction");
    if (r.threads < 0) return Fail(fmt::format("threads: must be >= 0, got {}", r.threads));
    if (r.eye && r.lookAt && (*r.eye - *r.lookAt).norm() == 0) return Fail("eye: is the same point as look_at");
    LUCENT_TRY(ValidateClip(r.clip));
    if (r.edges.enabled) LUCENT_TRY(spbr::ValidateEdges(r.edges));
    if (!(r.bgDim >= 0 && r.bgDim <= 1)) return Fail(fmt::format("bg_dim: must lie in [0, 1], got {}", r.bgDim));
    if (r.bgImage.empty() && (r.bgDim != 0 || r.bgFit != BackgroundFit::Cover))
        return Fail(fmt::format("{}: needs a photo (bg_image)", r.bgDim != 0 ? "bg_dim" : "bg_fit"));
    if (!r.bgImage.empty() && r.backend == Backend::Gpu)
        return Fail("bg_image: the GPU back end draws no photo background yet; use the CPU back end");
    return {};
}

bool RenderReadsNormals(const RenderRequest& r) {
    // A scene-named light and a named view read the walls and floors from the normals.
    return r.shading || r.upRule == UpRule::Auto || analysis::SceneLightNeedsOrientations(r.light.sceneName) ||
           r.viewFrom.has_value();
}

camera::Camera PreviewCamera(const RenderRequest& r, const camera::Camera& camera) {
    constexpr int kPreviewLongSide = 1024;
    if (!r.tileSize || std::max(camera.width, camera.height) <= kPreviewLongSide) return camera;
    const double shrink = double(kPreviewLongSide) / double(std::max(camera.width, camera.height));
    camera::Camera preview = camera;
    preview.width = std::max(1, int(std::lround(camera.width * shrink)));
    preview.height = std::max(1, int(std::lround(camera.height * shrink)));
    return preview;
}

Result<void> ValidateInputCount(const RenderRequest& r, std::size_t inputs) {
    if (r.inputOpacity.size() > 1 && r.inputOpacity.size() != inputs)
        return Fail(fmt::format("opacity: {} values for {} input{}: give one for all inputs or one per input",
                                r.inputOpacity.size(), inputs, inputs == 1 ? "" : "s"));
    return {};
}

std::vector<std::uint64_t> FramingSampleIds(std::uint64_t n) {
    std::vector<std::uint64_t> ids;
    if (n <= 200000) {
        ids.resize(n);
        for (std::uint64_t i = 0; i < n; ++i) ids[i] = i;
        return ids;
    }
    ids.resize(200000);
    for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = HashIndex(0x5eed, k) % n;
    return ids;
}

// Bounds of the bulk of the cloud: per axis the 0.1% and 99.9% quantiles of a seeded
// sample. Scans carry stray points (birds, reflections, a passer-by) far from the
// subject; framing the full box would leave the subject small in the middle.
Bounds FramingBoundsOfSample(std::array<std::vector<float>, 3> axis) {
    Bounds b;
    const std::size_t samples = axis[0].size();
    if (samples == 0) return b;
    for (int d = 0; d < 3; ++d) {
        auto& a = axis[std::size_t(d)];
        const std::size_t lo = samples / 1000, hi = samples - 1 - samples / 1000;
        std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(lo), a.end());
        b.min[d] = a[lo];
        std::nth_element(a.begin(), a.begin() + std::ptrdiff_t(hi), a.end());
        b.max[d] = a[hi];
    }
    return b;
}

Bounds FramingBounds(const PointCloud& cloud) {
    const std::size_t n = cloud.Size();
    if (n < kFramingSampleMinimum) return ComputeBounds(cloud);
    const std::vector<std::uint64_t> ids = FramingSampleIds(n);
    const std::size_t samples = ids.size();
    std::array<std::vector<float>, 3> axis{std::vector<float>(samples), std::vector<float>(samples),
                                           std::vector<float>(samples)};
    for (std::size_t k = 0; k < samples; ++k) {
        const std::size_t i = std::size_t(ids[k]);
        axis[0][k] = cloud.x[i], axis[1][k] = cloud.y[i], axis[2][k] = cloud.z[i];
    }
    return FramingBoundsOfSample(std::move(axis));
}

camera::Camera ResolveCamera(const RenderRequest& r, const PointCloud& cloud, const analysis::SceneOrientations* orientations) {
    return ResolveCamera(r, FramingBounds(cloud), cloud.origin, orientations);
}

camera::Camera ResolveCamera(const RenderRequest& r, Bounds b, const Eigen::Vector3d& origin,
                             const analysis::SceneOrientations* orientations) {
    if (b.Empty()) b.Extend(Eigen::Vector3f::Zero());
    Eigen::Vector3d lo = origin + b.min.cast<double>(), hi = origin + b.max.cast<double>();
    // One point, or points that all coincide (to the float offsets' resolution there):
    // no extent to fit, and an eye a micrometre away would sit on the point itself.
    const double resolution = 1e-6 * std::max(1.0, double(b.min.cwiseAbs().cwiseMax(b.max.cwiseAbs()).maxCoeff()));
    if ((hi - lo).maxCoeff() <= resolution) {
        const Eigen::Vector3d centre = 0.5 * (lo + hi), half = Eigen::Vector3d::Constant(0.5 * kPointFramingSide);
        lo = centre - half, hi = centre + half;
    }
    const Eigen::Vector3d up = r.up.value_or(Eigen::Vector3d::UnitZ());
    camera::Camera c = r.viewFrom ? figures::NamedViewCamera(*r.viewFrom, lo, hi, up, orientations, r.fovYDegrees,
                                                             r.orthographic, r.width, r.height)
                                  : camera::FrameBounds(lo, hi, up, r.fovYDegrees, r.orthographic, r.width, r.height);
    if (r.lookAt) {
        const Eigen::Vector3d offset = c.eye - c.lookAt;
        c.lookAt = *r.lookAt;
        if (!r.eye) c.eye = c.lookAt + offset;  // same direction and distance from the new target
    }
    if (r.eye) c.eye = *r.eye;
    if (r.orthoHeight) c.orthoHeight = *r.orthoHeight;
    return c;
}

figures::MapScale MapScaleOf(const RenderRequest& r, const RenderReport& report) {
    return figures::ScaleOf(report.camera, report.resolved.dpi ? report.resolved.dpi : r.dpi, report.unit);
}

// The on-screen direction of grid north (+Y of a projected CRS) in a plan, when the
// cloud has a CRS and the view looks down it: nothing for elevations.
std::optional<Eigen::Vector2d> NorthOnScreen(const RenderReport& report) {
    const camera::Camera& c = report.camera;
    if (!report.crsKnown || c.Forward().dot(Eigen::Vector3d(0, 0, -1)) < 0.99) return std::nullopt;
    const Eigen::Vector2d d(c.Right().y(), -c.TrueUp().y());  // +Y in screen x (right) and y (down)
    if (d.norm() < 1e-9) return std::nullopt;
    return d.normalized();
}

void DrawOverlays(ImageRGB& image, const RenderRequest& r, const RenderReport& report, const spbr::PixelWindow& window) {
    if (!r.scaleBar) return;
    if (window.width > 0)
        figures::DrawScaleBar(image, window.x, window.y, r.width, r.height, MapScaleOf(r, report), NorthOnScreen(report),
                              r.background);
    else
        figures::DrawScaleBar(image, MapScaleOf(r, report), NorthOnScreen(report), r.background);
}

spbr::FrameSettings MakeFrameSettings(const RenderRequest& r, const camera::Camera& camera, double crossSection) {
    spbr::FrameSettings frame;
    frame.camera = camera;
    frame.shading.kd = r.kd, frame.shading.ka = r.ka;
    frame.shading.background = r.background;
    frame.shading.lightWorld = shading::WorldLightDirection(r.light, camera).cast<float>();
    frame.shading.enabled = r.shading;
    frame.seed = r.seed;
    frame.threads = r.threads;
    frame.crossSection = crossSection;
    return frame;
}

Result<PreparedCloud> PrepareCloud(PointCloud cloud, const RenderRequest& r, const JobControl& job,
                                   std::vector<std::size_t> inputEnds) {
    LUCENT_TRY(Validate(r));
    LUCENT_CHECK(inputEnds.empty() || (std::is_sorted(inputEnds.begin(), inputEnds.end()) && inputEnds.back() == cloud.Size()));
    LUCENT_TRY(ValidateInputCount(r, std::max<std::size_t>(inputEnds.size(), 1)));
    if (r.opacityBy) {  // before the normals: a misspelt attribute should not cost their estimate
        auto attribute = FindOpacityAttribute(cloud, r.opacityBy->attribute);
        if (!attribute) return Fail(attribute.error());
    }
    PreparedCloud prepared;
    prepared.droppedPoints = index::DropNonFinitePoints(cloud, inputEnds);
    prepared.inputEnds = std::move(inputEnds);
    if (prepared.droppedPoints)
        job.Warn(fmt::format("dropped {} points with NaN or infinite coordinates", prepared.droppedPoints));
    if (r.clip.Active()) {  // before anything reads the cloud: removed points contribute nothing
        const std::size_t before = cloud.Size();
        auto kept = ClipCloud(cloud, r.clip, prepared.inputEnds, prepared.globalIds, r.threads);
        LUCENT_TRY(kept);
        prepared.clippedPoints = before - *kept;
        job.Note(fmt::format("clip: kept {} of {} points", *kept, before));
    }

    const bool lightNeedsOrientations = analysis::SceneLightNeedsOrientations(r.light.sceneName) || r.viewFrom.has_value();
    if (RenderReadsNormals(r)) {
        prepared.estimatedNormals = !cloud.HasNormals();
        LUCENT_TRY(EstimateMissingNormals(cloud, r.threads, job, r.edges.enabled));
    }
    LUCENT_TRY(Cancelled(job));

    // Up: given; else from the data when the normals are at hand; else the convention.
    const std::optional<Eigen::Vector3d> givenUp =
        r.up ? std::optional<Eigen::Vector3d>(r.up->normalized()) : std::nullopt;
    if ((!givenUp || lightNeedsOrientations) && cloud.HasNormals()) prepared.orientations = OrientationsOf(cloud, givenUp);
    if (givenUp) {
        prepared.up = *givenUp;
    } else if (prepared.orientations) {
        prepared.up = prepared.orientations->up;
        job.Note(fmt::format("up {} (auto: {}; --up to override)", analysis::FormatDirection(prepared.up),
                             prepared.orientations->upReason));
    } else {
        const analysis::UpConvention convention = analysis::ConventionalUp(cloud);
        prepared.up = convention.up;
        job.Note(fmt::format("up {} ({}: no normals to read it from without shading; --up auto to read it, --up to "
                             "override)",
                             analysis::FormatDirection(prepared.up), convention.name));
    }

    if (!r.colour) {
        // LoadScene has already judged each input of a scene; this is for a cloud given
        // directly, judged as one input.
        const ColourStats stats = MeasureColour(cloud);
        prepared.colour = DefaultColourMode(stats);
        if (const std::string note = ConstantColumnsNote(stats); !note.empty())
            job.Warn(fmt::format("the cloud's {}: colouring by {}", note,
                                 prepared.colour == ColourMode::Uniform ? "uniform grey" : Name(prepared.colour)));
    } else {
        prepared.colour = *r.colour;
    }
    LUCENT_TRY(Colourize(cloud, prepared.colour, PackRgb(200, 200, 200), prepared.up));
    prepared.cloud = std::move(cloud);
    return prepared;
}

Result<PreparedCloud> ClipPreparedCloud(const PreparedCloud& full, const ClipRegion& clip, int threads,
                                        const JobControl& job) {
    LUCENT_TRY(ValidateClip(clip));
    const std::vector<char> keep = KeptMask(full.cloud, clip, threads);
    PreparedCloud out;
    out.inputEnds = full.inputEnds;
    out.colour = full.colour, out.up = full.up, out.orientations = full.orientations;
    out.droppedPoints = full.droppedPoints;
    out.estimatedNormals = full.estimatedNormals;
    out.globalIds = full.globalIds;  // composed: the kept points' ids among the original's
    const std::size_t kept = CopyKeptPoints(full.cloud, keep, out.cloud, out.inputEnds, out.globalIds);
    if (kept == 0) return Fail(NothingKeptMessage(clip, full.cloud.Size()));
    out.clippedPoints = full.cloud.Size() - kept;
    if (out.clippedPoints == 0 && full.globalIds.empty()) out.globalIds.clear();  // ids are the indices
    // Normals (and curvature) Lucent estimated came from neighbours the clip removed.
    const bool hadCurvature = full.cloud.FindAttribute("curvature") != nullptr;
    if (full.estimatedNormals && out.clippedPoints > 0) {
        out.cloud.nx.clear(), out.cloud.ny.clear(), out.cloud.nz.clear();
        std::erase_if(out.cloud.attributes, [](const Attribute& a) { return a.name == "curvature"; });
        LUCENT_TRY(EstimateMissingNormals(out.cloud, threads, job, hadCurvature));
    }
    return out;
}

// A scene-named light turned into its world direction for `camera`. top and bottom
// keep their names (they follow --up in the equivalent command); the others become the
// vector they resolved to.
Result<void> ResolveNamedLight(const PreparedCloud& prepared, const camera::Camera& camera, shading::Light& light) {
    if (light.sceneName.empty()) return {};
    analysis::SceneOrientations upOnly;
    upOnly.up = prepared.up;
    auto direction = analysis::ResolveSceneLight(light.sceneName, prepared.orientations ? *prepared.orientations : upOnly, camera);
    LUCENT_TRY(direction);
    light.direction = *direction;
    light.space = shading::LightSpace::World;
    if (light.sceneName != "top" && light.sceneName != "bottom") light.sceneName.clear();
    return {};
}

// The request's photo fitted to its image, when it has one and renders in one piece (a
// tiled print fits each tile itself).
Result<std::optional<PhotoBackground>> LoadPhotoOf(const RenderRequest& r) {
    if (r.bgImage.empty() || r.tileSize) return std::optional<PhotoBackground>();
    auto photo = PhotoBackground::Load(r.bgImage, r.bgFit, r.bgDim, r.background, r.width, r.height);
    if (!photo) return Fail(photo.error());
    return std::optional<PhotoBackground>(std::move(*photo));
}

// What PrepareRenderOver leaves in the prepared cloud: everything another render of it
// reuses (a viewer, an animation), or only what this one needs (a single render drops
// the density estimate before the splat buffer takes its memory: 4 bytes per point less
// at the peak).
enum class Reuse { Keep, OneRender };

// PrepareRender with the request's photo already read (RenderCloud reads it first, so a
// bad photo fails before the cloud is prepared).
Result<PreparedRender> PrepareRenderOver(PreparedCloud& prepared, const RenderRequest& request, const JobControl& job,
                                         const std::optional<PhotoBackground>& photo, SubsetShare share = {},
                                         Reuse reuse = Reuse::Keep) {
    const auto start = std::chrono::steady_clock::now();
    std::span<const float> feature;
    if (request.edges.enabled) {  // first: it may add the curvature column to the cloud
        auto f = EnsureCurvature(prepared.cloud, request.threads, job);
        LUCENT_TRY(f);
        feature = *f;
    }
    const PointCloud& cloud = prepared.cloud;
    PreparedRender out;
    RenderReport& report = out.report;
    // The request as rendered: up made explicit, a named light resolved for its camera.
    report = StartReport(request, prepared.up, cloud.crs, job);
    report.camera = ResolveCamera(report.resolved, cloud, prepared.orientations ? &*prepared.orientations : nullptr);
    const camera::Camera sizing = PreviewCamera(request, report.camera);  // s and the auto point size
    LUCENT_TRY(ResolveNamedLight(prepared, report.camera, report.resolved.light));
    const RenderRequest& r = report.resolved;
    if (!request.light.sceneName.empty()) {
        const Eigen::Vector3d& d = r.light.direction;
        // + 0.0 turns -0 into 0 for the printed line.
        job.Note(fmt::format("light {}: {:.6g},{:.6g},{:.6g} (world)", request.light.sceneName, d.x() + 0.0, d.y() + 0.0,
                             d.z() + 0.0));
    }
    report.points = cloud.Size();
    report.colour = prepared.colour;
    report.estimatedNormals = prepared.estimatedNormals;
    report.lightWorld = shading::WorldLightDirection(r.light, report.camera);
    if (const auto w = shading::ValidateCoefficients(r.kd, r.ka); !w->empty()) job.Warn(*w);

    auto targets = TargetsOf(prepared, r, job);
    if (!targets) return Fail(targets.error());  // not LUCENT_TRY: it would copy
    report.pointSizePx = r.pointSizePx.value_or(1.0);
    if (r.crossSection) {
        // s given: the side it means at the look-at distance, for the report alone.
        report.pointSizePx = spbr::PointSizeOfCrossSection(sizing, *r.crossSection);
    } else if (!r.pointSizePx && targets->noSurface) {
        // Nothing for the ladder to measure; its largest side makes the points easy to find.
        report.pointSizePx = spbr::kPointSizeLadderPx.back();
        job.Note(fmt::format("point size {} px (auto: no surface to close, the points coincide; --point-size to "
                             "override)", report.pointSizePx));
    } else if (!r.pointSizePx && targets->needsArea) {
        // Each point counts with its group's target, on its group's own area estimate.
        const OpacityGroups& g = targets->groups;
        const spbr::PointSizeChoice choice = spbr::ChoosePointSize(cloud, prepared.areaPerPoint, g.groupOfPoint, g.target,
                                                                   sizing, kAutoShortArea, r.threads);
        report.pointSizePx = choice.pointSizePx;
        // A choice is a note; a ladder that ends short of its goal is a warning.
        const std::string note = AutoPointSizeNote(
            choice, targets->single ? fmt::format("opacity {}", *g.target[0]) : std::string("their target opacity"));
        if (choice.reached) job.Note(note);
        else job.Warn(note);
    }
    out.frame = MakeFrameSettings(r, report.camera,
                                  r.crossSection.value_or(spbr::DefaultCrossSection(sizing, report.pointSizePx)));
    if (photo) out.frame.backgroundImage = std::make_shared<const ImageRGB>(photo->Region(0, 0, r.width, r.height, r.threads));
    const spbr::FrameSettings& frame = out.frame;
    report.crossSection = frame.crossSection;

    const bool sizeGiven = r.pointSizePx.has_value() || r.crossSection.has_value();
    auto multiplicity = MultiplicitiesOf(prepared, *targets, r, frame.crossSection, sizeGiven, job, report);
    if (!multiplicity) return Fail(multiplicity.error());  // not LUCENT_TRY: it would copy
    if (reuse == Reuse::OneRender) {
        LargeVector<float>().swap(prepared.areaPerPoint);  // its pages go to the splat buffer
        prepared.areaGroups.clear();
    }
    spbr::SplatBufferPart part;
    part.ids = prepared.globalIds;
    part.subsetBegin = share.begin, part.subsetEnd = share.end;
    std::vector<std::uint32_t> edgeColours;
    if (r.edges.enabled) {
        if (multiplicity->empty()) multiplicity->assign(cloud.Size(), 1);  // natural density: each drawn once
        report.edgePoints = spbr::RaiseEdgeMultiplicities(*multiplicity, feature, r.edges, r.repeat, r.seed, prepared.globalIds);
        job.Note(fmt::format("edges: {} of {} points above surface variation {}", report.edgePoints, cloud.Size(),
                             r.edges.threshold));
        if (r.edges.colour) edgeColours = spbr::EdgeColours(cloud.rgba, feature, r.edges), part.rgba = edgeColours;
    }
    report.clippedPoints = prepared.clippedPoints;
    out.buffer = spbr::BuildSplatBuffer(cloud, *multiplicity, r.repeat, r.seed, job.progress, part, job.cancel);
    LUCENT_TRY(Cancelled(job));
    report.storedSplats = out.buffer.splats.size();
    report.draws = out.buffer.DrawCount();
    report.bufferBytes = out.buffer.MemoryBytes();
    ReleaseRecycledMemory();  // the preparation's temporaries: a viewer holds the buffer for long
    report.secondsPrepare = SecondsSince(start);
    return out;
}

RenderReport StartReport(const RenderRequest& request, const Eigen::Vector3d& up, const CoordinateSystem& crs,
                         const JobControl& job) {
    RenderReport report;
    report.resolved = request;
    report.resolved.up = up;
    report.up = up;
    report.unit = figures::LinearUnitOf(crs);
    report.crsKnown = !crs.Empty();
    // A map scale is the view height in the cloud's unit.
    if (request.scale) {
        report.resolved.dpi = request.dpi.value_or(kDefaultPrintDpi);
        report.resolved.orthoHeight =
            figures::WorldPerPixelAtScale(*request.scale, *report.resolved.dpi, report.unit) * request.height;
    } else if (request.metresPerPixel) {
        report.resolved.orthoHeight = *request.metresPerPixel / report.unit.metres * request.height;
    }
    if ((request.scale || request.metresPerPixel || request.scaleBar) && !report.unit.fromCrs)
        job.Note("unit: metres (the cloud names no CRS unit)");
    return report;
}

Result<PreparedRender> PrepareRender(PreparedCloud& prepared, const RenderRequest& request, const JobControl& job,
                                     SubsetShare share) {
    LUCENT_TRY(Validate(request));
    auto photo = LoadPhotoOf(request);
    if (!photo) return Fail(photo.error());
    return PrepareRenderOver(prepared, request, job, *photo, share);
}

Result<spbr::FrameSettings> FrameFor(const PreparedCloud& cloud, const PreparedRender& prepared,
                                     const RenderRequest& request, const camera::Camera& camera) {
    LUCENT_TRY(Validate(request));
    RenderRequest r = request;
    r.up = cloud.up;
    LUCENT_TRY(ResolveNamedLight(cloud, camera, r.light));
    spbr::FrameSettings frame = MakeFrameSettings(r, camera, prepared.frame.crossSection);
    frame.seed = prepared.frame.seed;  // the buffer's subsets and splat sizes were drawn with it
    frame.backgroundImage = prepared.frame.backgroundImage;  // fitted to the prepared size
    return frame;
}

Result<std::unique_ptr<spbr::ProgressiveRenderer>> MakeRenderer(Backend backend, const spbr::SplatBuffer& buffer) {
    if (backend == Backend::Cpu)
        return std::unique_ptr<spbr::ProgressiveRenderer>(std::make_unique<render_cpu::StochasticRenderer>(buffer));
#ifdef LUCENT_HAVE_GL
    auto gl = render_gpu::GlRenderer::Create(buffer);
    if (!gl) return Fail(gl.error());
    return std::unique_ptr<spbr::ProgressiveRenderer>(std::move(*gl));
#else
    return Fail("backend: this Lucent was built without OpenGL (LUCENT_BUILD_VIEWER off): use the CPU back end");
#endif
}

Result<RenderResult> RenderCloud(PointCloud cloud, const RenderRequest& r, const JobControl& job,
                                 std::vector<std::size_t> inputEnds) {
    LUCENT_TRY(Validate(r));
    if (r.tileSize) return Fail("tile_size: a tiled print streams to a PNG file (RenderTiledPrint, `lucent render -o OUT.png`)");
    auto photo = LoadPhotoOf(r);  // before the cloud's preparation: a bad photo fails fast
    if (!photo) return Fail(photo.error());
#ifdef LUCENT_HAVE_GL
    // The GPU path needs a context before anything large is built: the caller's current
    // one (e.g. made before reading the files, to fail early), else a headless one.
    std::unique_ptr<render_gpu::HeadlessContext> context;
    if (r.backend == Backend::Gpu && !render_gpu::HasCurrentEglContext()) {
        auto created = render_gpu::HeadlessContext::Create();
        if (!created) return Fail(created.error());
        context = std::move(*created);
    }
#endif
    auto preparedCloud = PrepareCloud(std::move(cloud), r, job, std::move(inputEnds));
    if (!preparedCloud) return Fail(preparedCloud.error());  // not LUCENT_TRY: it would copy
    auto prepared = PrepareRenderOver(*preparedCloud, r, job, *photo, {}, Reuse::OneRender);
    if (!prepared) return Fail(prepared.error());  // not LUCENT_TRY: it would copy
    *preparedCloud = PreparedCloud();  // the buffer holds everything the renderer reads
    RenderResult result;
    result.report = prepared->report;
    const auto renderStart = std::chrono::steady_clock::now();
    if (r.backend == Backend::Cpu) {
        // The CPU renderer itself rather than the interface: it takes the progress bar and
        // the cancel token, and counts its draws.
        render_cpu::StochasticRenderer cpu(prepared->buffer);
        result.image = cpu.Render(prepared->frame, job.progress, job.cancel);
        LUCENT_TRY(Cancelled(job));
        result.report.draws = cpu.Stats().draws;
        result.report.renderer = "cpu";
    } else {
        auto renderer = MakeRenderer(r.backend, prepared->buffer);
        if (!renderer) return Fail(renderer.error());  // not LUCENT_TRY: it would copy
        result.image = (*renderer)->Render(prepared->frame);
#ifdef LUCENT_HAVE_GL
        result.report.renderer = render_gpu::CurrentRenderer() + (context ? " (EGL " + context->Platform() + ")" : "");
#endif
    }
    result.report.secondsRender = SecondsSince(renderStart);
    DrawOverlays(result.image, r, result.report);
    return result;
}

std::vector<std::pair<std::string, std::string>> DescribeRender(const RenderRequest& r, const RenderReport& report) {
    std::vector<std::pair<std::string, std::string>> kv;
    kv.emplace_back("Software", "Lucent (SPBR, shading as opacity control)");
    RenderRequest used = report.resolved;
    used.pointSizePx = report.pointSizePx;  // auto resolved: the command reproduces the image whatever auto becomes
    kv.emplace_back("lucent:command", "lucent render" + EquivalentOptions(used, report.camera));
    kv.emplace_back("lucent:points", std::to_string(report.points));
    kv.emplace_back("lucent:repeat", std::to_string(r.repeat));
    kv.emplace_back("lucent:kd", fmt::format("{}", r.kd));
    kv.emplace_back("lucent:ka", fmt::format("{}", r.ka));
    kv.emplace_back("lucent:light-world", Vec(report.lightWorld));
    kv.emplace_back("lucent:background", Vecf(r.background));
    kv.emplace_back("lucent:cross-section", fmt::format("{:.9g}", report.crossSection));
    kv.emplace_back("lucent:point-size", fmt::format("{:.6g}", report.pointSizePx));
    kv.emplace_back("lucent:seed", std::to_string(r.seed));
    if (r.clip.Active()) kv.emplace_back("lucent:clipped-points", std::to_string(report.clippedPoints));
    if (r.edges.enabled) kv.emplace_back("lucent:edge-points", std::to_string(report.edgePoints));
    if (!r.bgImage.empty()) kv.emplace_back("lucent:bg-image", r.bgImage.string());
    if (!report.renderer.empty()) kv.emplace_back("lucent:renderer", report.renderer);
    if (report.camera.orthographic) kv.emplace_back("lucent:scale", figures::Describe(MapScaleOf(r, report)));
    return kv;
}

std::string EquivalentOptions(const RenderRequest& r, const camera::Camera& c) {
    std::string s = fmt::format(" --size {}x{} --repeat {} --bg {} --kd {} --ka {} --light {} --light-space {}", r.width,
                                r.height, r.repeat, Vecf(r.background), r.kd, r.ka, shading::FormatLight(r.light, r.up.value_or(Eigen::Vector3d::UnitZ())),
                                r.light.space == shading::LightSpace::View ? "view" : "world");
    s += fmt::format(" --eye {} --look-at {}", Vec(c.eye), Vec(c.lookAt));
    if (r.up) s += fmt::format(" --up {}", Vec(*r.up));
    else if (r.upRule == UpRule::Auto) s += " --up auto";
    if (r.viewFrom) s += fmt::format(" --view-from {}", figures::Name(*r.viewFrom));
    if (c.orthographic && r.scale) s += fmt::format(" --ortho --scale 1:{} --dpi {}", *r.scale, r.dpi.value_or(kDefaultPrintDpi));
    else if (c.orthographic && r.metresPerPixel) s += fmt::format(" --ortho --m-per-px {}", *r.metresPerPixel);
    else if (c.orthographic) s += fmt::format(" --ortho --ortho-height {:.9g}", c.orthoHeight);
    else s += fmt::format(" --fov {}", c.fovYDegrees);
    if (r.dpi && !r.scale) s += fmt::format(" --dpi {}", *r.dpi);
    if (r.scaleBar) s += " --scale-bar";
    if (!r.inputOpacity.empty()) {
        s += " --opacity ";
        for (std::size_t k = 0; k < r.inputOpacity.size(); ++k) s += fmt::format("{}{}", k ? "," : "", r.inputOpacity[k]);
    } else if (r.opacity) {
        s += fmt::format(" --opacity {}", *r.opacity);
    } else {
        s += " --natural-density";
    }
    if (r.opacityBy) s += " --opacity-by " + FormatOpacityBy(*r.opacityBy);
    if (r.crossSection) s += fmt::format(" --cross-section {}", *r.crossSection);  // shortest text that reads back exactly
    else s += r.pointSizePx ? fmt::format(" --point-size {}", *r.pointSizePx) : std::string(" --point-size auto");
    s += fmt::format(" --seed {}", r.seed);
    if (!r.shading) s += " --no-shading";
    if (r.colour) s += fmt::format(" --color {}", Name(*r.colour));
    s += ClipOptions(r.clip);
    if (r.edges.enabled) {
        s += fmt::format(" --edges --edge-strength {} --edge-threshold {}", r.edges.strength, r.edges.threshold);
        if (r.edges.colour) s += " --edge-color " + Vecf(*r.edges.colour);
    }
    if (!r.bgImage.empty())
        s += fmt::format(" --bg-image {} --bg-fit {} --bg-dim {}", ShellWord(r.bgImage.string()), Name(r.bgFit), r.bgDim);
    if (r.tileSize) s += fmt::format(" --tile-size {}", *r.tileSize);
    return s;
}

}  // namespace lucent::pipelines
