#include "lucent/pipelines/RenderPipeline.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <fmt/core.h>

#include "lucent/core/Random.h"
#include "lucent/index/NormalEstimation.h"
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

std::string Percent(double fraction) { return fmt::format("{:.2g}%", 100 * fraction); }

std::string AutoPointSizeNote(const spbr::PointSizeChoice& c, double opacity) {
    const auto& ladder = spbr::kPointSizeLadderPx;
    const std::size_t k = std::size_t(std::find(ladder.begin(), ladder.end(), c.pointSizePx) - ladder.begin());
    std::string why;
    if (k == 0) {
        why = fmt::format("points short of opacity {} however many subsets draw them carry {} of the visible area", opacity,
                          Percent(c.shortAreaFraction[0]));
    } else {
        why = fmt::format("at {} px, points short of opacity {} however many subsets draw them would carry {} of the "
                          "visible area; at {} px {}",
                          ladder[k - 1], opacity, Percent(c.shortAreaFraction[k - 1]), c.pointSizePx,
                          Percent(c.shortAreaFraction[k]));
    }
    if (!c.reached) why += fmt::format(", above the {} the ladder's largest side aims for", Percent(kAutoShortArea));
    return fmt::format("point size {} px (auto: {}; --point-size to override)", c.pointSizePx, why);
}

}  // namespace

Result<void> Validate(const RenderRequest& r) {
    if (r.width < 1 || r.height < 1 || r.width > 32768 || r.height > 32768 ||
        std::int64_t(r.width) * r.height > (std::int64_t(1) << 28))
        return Fail(fmt::format("size: {}x{} is out of range (each side 1..32768, at most 268M pixels)", r.width,
                                r.height));
    if (r.repeat < 1 || r.repeat > 65536) return Fail(fmt::format("repeat: must lie in [1, 65536], got {}", r.repeat));
    LUCENT_TRY(shading::ValidateCoefficients(r.kd, r.ka));
    if (!(r.fovYDegrees > 0 && r.fovYDegrees < 180)) return Fail(fmt::format("fov: must lie in (0, 180), got {}", r.fovYDegrees));
    if (r.orthoHeight && !(*r.orthoHeight > 0)) return Fail(fmt::format("ortho_height: must be positive, got {}", *r.orthoHeight));
    if (r.opacity && !(*r.opacity > 0 && *r.opacity < 1)) return Fail(fmt::format("opacity: must lie in (0, 1), got {}", *r.opacity));
    if (r.pointSizePx && !(*r.pointSizePx > 0 && *r.pointSizePx <= 64))
        return Fail(fmt::format("point_size: must lie in (0, 64], got {}", *r.pointSizePx));
    if (!(r.up.norm() > 0) || !r.up.allFinite()) return Fail("up: must be a non-zero direction");
    if (!(r.light.direction.norm() > 0) || !r.light.direction.allFinite()) return Fail("light: must be a non-zero direction");
    if (r.threads < 0) return Fail(fmt::format("threads: must be >= 0, got {}", r.threads));
    if (r.eye && r.lookAt && (*r.eye - *r.lookAt).norm() == 0) return Fail("eye: is the same point as look_at");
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
Bounds FramingBounds(const PointCloud& cloud) {
    const std::size_t n = cloud.Size();
    if (n < 1000) return ComputeBounds(cloud);
    const std::vector<std::uint64_t> ids = FramingSampleIds(n);
    const std::size_t samples = ids.size();
    std::array<std::vector<float>, 3> axis{std::vector<float>(samples), std::vector<float>(samples),
                                           std::vector<float>(samples)};
    for (std::size_t k = 0; k < samples; ++k) {
        const std::size_t i = std::size_t(ids[k]);
        axis[0][k] = cloud.x[i], axis[1][k] = cloud.y[i], axis[2][k] = cloud.z[i];
    }
    Bounds b;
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

camera::Camera ResolveCamera(const RenderRequest& r, const PointCloud& cloud) {
    Bounds b = FramingBounds(cloud);
    if (b.Empty()) b.Extend(Eigen::Vector3f::Zero());
    Eigen::Vector3d lo = cloud.origin + b.min.cast<double>(), hi = cloud.origin + b.max.cast<double>();
    // One point, or points that all coincide (to the float offsets' resolution there):
    // no extent to fit, and an eye a micrometre away would sit on the point itself.
    const double resolution = 1e-6 * std::max(1.0, double(b.min.cwiseAbs().cwiseMax(b.max.cwiseAbs()).maxCoeff()));
    if ((hi - lo).maxCoeff() <= resolution) {
        const Eigen::Vector3d centre = 0.5 * (lo + hi), half = Eigen::Vector3d::Constant(0.5 * kPointFramingSide);
        lo = centre - half, hi = centre + half;
    }
    camera::Camera c = camera::FrameBounds(lo, hi, r.up, r.fovYDegrees, r.orthographic, r.width, r.height);
    if (r.lookAt) {
        const Eigen::Vector3d offset = c.eye - c.lookAt;
        c.lookAt = *r.lookAt;
        if (!r.eye) c.eye = c.lookAt + offset;  // same direction and distance from the new target
    }
    if (r.eye) c.eye = *r.eye;
    if (r.orthoHeight) c.orthoHeight = *r.orthoHeight;
    return c;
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

Result<PreparedCloud> PrepareCloud(PointCloud cloud, const RenderRequest& r, const JobControl& job) {
    LUCENT_TRY(Validate(r));
    PreparedCloud prepared;
    prepared.droppedPoints = index::DropNonFinitePoints(cloud);
    if (prepared.droppedPoints)
        job.Warn(fmt::format("dropped {} points with NaN or infinite coordinates", prepared.droppedPoints));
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
    LUCENT_TRY(Colourize(cloud, prepared.colour));
    if (r.shading && !cloud.HasNormals()) {
        // Step 1 on the fly, with the defaults of `lucent normals`: the image is the one
        // that rendering its output would give.
        index::NormalOptions options;
        options.threads = r.threads;
        options.cancel = job.cancel;
        auto normals = index::EstimateNormals(cloud, options, job.progress);
        LUCENT_TRY(normals);
        prepared.estimatedNormals = true;
        job.Warn(fmt::format("the cloud has no normals: estimated them by PCA over a radius of {:.6g} ({:.1f} neighbours "
                             "on average, {} points without a normal); save them with `lucent normals` to skip this",
                             normals->radius, normals->meanNeighbours, normals->zeroNormals));
    }
    LUCENT_TRY(Cancelled(job));
    prepared.cloud = std::move(cloud);
    return prepared;
}

Result<PreparedRender> PrepareRender(PreparedCloud& prepared, const RenderRequest& r, const JobControl& job) {
    LUCENT_TRY(Validate(r));
    const PointCloud& cloud = prepared.cloud;
    const auto start = std::chrono::steady_clock::now();
    PreparedRender out;
    RenderReport& report = out.report;
    report.points = cloud.Size();
    report.colour = prepared.colour;
    report.estimatedNormals = prepared.estimatedNormals;
    report.camera = ResolveCamera(r, cloud);
    report.lightWorld = shading::WorldLightDirection(r.light, report.camera);
    if (const auto w = shading::ValidateCoefficients(r.kd, r.ka); !w->empty()) job.Warn(*w);

    if (r.opacity) {
        std::vector<float>& area = prepared.areaPerPoint;
        if (area.size() != cloud.Size()) {
            area = spbr::EstimateAreaPerPoint(cloud, 64, r.threads, job.progress, job.cancel);
            if (IsCancelled(job.cancel)) area.clear();
        }
        LUCENT_TRY(Cancelled(job));
    }
    // One point, or all at one place: no area per point to reach an opacity with.
    const bool noSurface = r.opacity && std::all_of(prepared.areaPerPoint.begin(), prepared.areaPerPoint.end(),
                                                    [](float a) { return !(a > 0); });
    report.pointSizePx = r.pointSizePx.value_or(1.0);
    if (!r.pointSizePx && noSurface) {
        // Nothing for the ladder to measure; its largest side makes the points easy to find.
        report.pointSizePx = spbr::kPointSizeLadderPx.back();
        job.Warn(fmt::format("point size {} px (auto: no surface to close, the points coincide; --point-size to "
                             "override)", report.pointSizePx));
    } else if (!r.pointSizePx && r.opacity) {
        const spbr::PointSizeChoice choice =
            spbr::ChoosePointSize(cloud, prepared.areaPerPoint, report.camera, *r.opacity, kAutoShortArea, r.threads);
        report.pointSizePx = choice.pointSizePx;
        job.Warn(AutoPointSizeNote(choice, *r.opacity));
    }
    out.frame = MakeFrameSettings(r, report.camera, spbr::DefaultCrossSection(report.camera, report.pointSizePx));
    const spbr::FrameSettings& frame = out.frame;
    report.crossSection = frame.crossSection;

    std::vector<std::uint16_t> multiplicity;
    if (noSurface) {
        // Drawn once, a point would show in 1 of L_R subsets, nearly black; drawn in
        // every subset it shows at full colour.
        job.Warn(fmt::format("no surface around the points ({} in one place): each is drawn in every subset, opaque",
                             cloud.Size()));
        multiplicity.assign(cloud.Size(), std::uint16_t(r.repeat));
    } else if (r.opacity) {
        spbr::OpacityOptions o;
        o.opacity = *r.opacity, o.crossSection = frame.crossSection, o.repeat = r.repeat, o.seed = r.seed;
        auto m = spbr::MultiplicitiesForOpacity(prepared.areaPerPoint, o);
        if (!m) return Fail(m.error());  // not LUCENT_TRY: it would copy
        report.meanMultiplicity = m->mean;
        // Under auto the note above has said how much area stays short.
        if (m->capped && r.pointSizePx)
            job.Warn(fmt::format("{} of {} points would need more than L_R = {} subsets to reach opacity {}, which no L_R "
                                 "reaches at this point size: raise the point size (or --point-size auto) for full "
                                 "opacity there",
                                 m->capped, cloud.Size(), r.repeat, *r.opacity));
        multiplicity = std::move(m->perPoint);
    }
    out.buffer = spbr::BuildSplatBuffer(cloud, multiplicity, r.repeat, r.seed, job.progress, {}, job.cancel);
    LUCENT_TRY(Cancelled(job));
    report.storedSplats = out.buffer.splats.size();
    report.draws = out.buffer.DrawCount();
    report.bufferBytes = out.buffer.MemoryBytes();
    report.secondsPrepare = SecondsSince(start);
    return out;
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

Result<RenderResult> RenderCloud(PointCloud cloud, const RenderRequest& r, const JobControl& job) {
    LUCENT_TRY(Validate(r));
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
    auto preparedCloud = PrepareCloud(std::move(cloud), r, job);
    if (!preparedCloud) return Fail(preparedCloud.error());  // not LUCENT_TRY: it would copy
    auto prepared = PrepareRender(*preparedCloud, r, job);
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
    return result;
}

std::vector<std::pair<std::string, std::string>> DescribeRender(const RenderRequest& r, const RenderReport& report) {
    std::vector<std::pair<std::string, std::string>> kv;
    kv.emplace_back("Software", "Lucent (SPBR, shading as opacity control)");
    RenderRequest used = r;
    used.pointSizePx = report.pointSizePx;  // auto resolved: the command reproduces the image whatever auto becomes
    kv.emplace_back("lucent:command", "lucent render" + EquivalentOptions(used, report.camera));
    kv.emplace_back("lucent:points", std::to_string(report.points));
    kv.emplace_back("lucent:repeat", std::to_string(r.repeat));
    kv.emplace_back("lucent:kd", fmt::format("{}", r.kd));
    kv.emplace_back("lucent:ka", fmt::format("{}", r.ka));
    kv.emplace_back("lucent:light-world", Vec(report.lightWorld));
    kv.emplace_back("lucent:background", Vecf(r.background));
    kv.emplace_back("lucent:cross-section", fmt::format("{:.9g}", report.crossSection));
    kv.emplace_back("lucent:point-size", fmt::format("{}", report.pointSizePx));
    kv.emplace_back("lucent:seed", std::to_string(r.seed));
    if (!report.renderer.empty()) kv.emplace_back("lucent:renderer", report.renderer);
    return kv;
}

std::string EquivalentOptions(const RenderRequest& r, const camera::Camera& c) {
    std::string s = fmt::format(" --size {}x{} --repeat {} --bg {} --kd {} --ka {} --light {} --light-space {}", r.width,
                                r.height, r.repeat, Vecf(r.background), r.kd, r.ka, shading::FormatLight(r.light, r.up),
                                r.light.space == shading::LightSpace::View ? "view" : "world");
    s += fmt::format(" --eye {} --look-at {} --up {}", Vec(c.eye), Vec(c.lookAt), Vec(r.up));
    if (c.orthographic) s += fmt::format(" --ortho --ortho-height {:.9g}", c.orthoHeight);
    else s += fmt::format(" --fov {}", c.fovYDegrees);
    if (r.opacity) s += fmt::format(" --opacity {}", *r.opacity);
    else s += " --natural-density";
    s += r.pointSizePx ? fmt::format(" --point-size {}", *r.pointSizePx) : std::string(" --point-size auto");
    s += fmt::format(" --seed {}", r.seed);
    if (!r.shading) s += " --no-shading";
    if (r.colour) s += fmt::format(" --color {}", Name(*r.colour));
    return s;
}

}  // namespace lucent::pipelines
