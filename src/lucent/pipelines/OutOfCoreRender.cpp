#include "lucent/pipelines/OutOfCoreRender.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/analysis/SceneLights.h"
#include "lucent/analysis/SurfaceSample.h"
#include "lucent/analysis/UpDirection.h"
#include "lucent/index/KthDistanceNearQueries.h"
#include "lucent/index/NeighbourGrid.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/spbr/OpacityControl.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/spbr/SubsetSums.h"

namespace lucent::pipelines {
namespace {

// Bytes per point of the working sets, for sizing tiles and groups: a tile point holds
// its position and id (20) and its grid entry with the build's sort (34); a group point
// its copy (28), id and multiplicity (10) and its splat (28), with the build's sort.
constexpr double kTilePointBytes = 64;
constexpr double kGroupPointBytes = 120;
// What the job holds besides the working sets: the blocks being read (8 MiB of
// records), the samples and the radius sample's neighbourhoods.
constexpr std::uint64_t kFixedBytes = std::uint64_t(16) << 20;
// The least working set worth running with.
constexpr std::uint64_t kMinimumWorkingBytes = std::uint64_t(1) << 20;
constexpr int kAreaNeighbours = 64;  // EstimateAreaPerPoint's default

double SecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What the out-of-core render cannot do yet; empty when it can.
std::string OutOfScope(std::span<const std::filesystem::path> inputs, const RenderRequest& r) {
    if (inputs.size() != 1) return "one input file (merge them with lucent convert first)";
    if (!io::CanStreamPointCloud(inputs[0])) return "PLY, LAS or LAZ input (lucent convert it to .las first)";
    if (r.clip.Active()) return "no clip";
    if (r.edges.enabled) return "no --edges";
    if (r.opacityBy || r.inputOpacity.size() > 1) return "one target opacity for every point (no --opacity-by)";
    if (r.backend != Backend::Cpu) return "the CPU back end";
    if (r.colour && *r.colour != ColourMode::Rgb && *r.colour != ColourMode::Uniform) return "--color rgb or uniform";
    return {};
}

// The finite points of a block (the ids the in-core render gives them), copied only when
// the block has a non-finite one.
template <class F>
Result<void> VisitFinite(const PointCloud& block, std::uint64_t& nextId, PointCloud& scratch, F&& visit) {
    bool allFinite = true;
    for (std::size_t i = 0; i < block.Size() && allFinite; ++i)
        allFinite = std::isfinite(block.x[i]) && std::isfinite(block.y[i]) && std::isfinite(block.z[i]);
    const PointCloud* finite = &block;
    if (!allFinite) {
        scratch = block;
        index::DropNonFinitePoints(scratch);
        finite = &scratch;
    }
    LUCENT_TRY(visit(*finite, nextId));
    nextId += finite->Size();
    return {};
}

// The passes over the input's finite points, with what they cost: the largest anonymous
// resident memory seen after a block (the budget's measure; the kernel keeps no peak of
// it) and their number.
class InputPasses {
public:
    InputPasses(const std::filesystem::path& input, const JobControl& job) : input_(input), job_(job) {}
    // One pass: visit(block, firstId) for each block of finite points.
    template <class F>
    Result<void> Run(const std::string& stage, F&& visit) {
        io::ReadOptions options;
        options.progress = [&](std::string_view, double f) { ReportProgress(job_.progress, stage, f); };
        std::uint64_t nextId = 0;
        PointCloud scratch;
        auto streamed = io::StreamPointCloud(input_, options, [&](const PointCloud& block, std::uint64_t) -> Result<void> {
            if (IsCancelled(job_.cancel)) return Fail("cancelled");
            auto visited = VisitFinite(block, nextId, scratch, visit);
            peakAnonymous_ = std::max(peakAnonymous_, AnonymousResidentBytes());
            return visited;
        });
        if (!streamed) return streamed;
        ++passes_;
        ReportProgress(job_.progress, stage, 1.0);
        return {};
    }
    const std::filesystem::path& Input() const { return input_; }
    std::uint64_t PeakAnonymous() const { return peakAnonymous_; }
    int Count() const { return passes_; }

private:
    const std::filesystem::path& input_;
    const JobControl& job_;
    std::uint64_t peakAnonymous_ = 0;
    int passes_ = 0;
};

// Pass 1: what the whole cloud says of itself.
struct CloudSummary {
    std::uint64_t points = 0;  // finite
    Bounds bounds;             // offsets from origin
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    CoordinateSystem crs;
    ColourStats colour;
    bool hasNormals = false, hasColour = false;
};

Result<CloudSummary> Summarise(InputPasses& in) {
    CloudSummary s;
    bool first = true;
    LUCENT_TRY(in.Run("out of core: counting", [&](const PointCloud& b, std::uint64_t) -> Result<void> {
        if (first) s.origin = b.origin, s.crs = b.crs, s.hasNormals = b.HasNormals(), s.hasColour = b.HasColour(), first = false;
        const Bounds bb = ComputeBounds(b);
        if (!bb.Empty()) s.bounds.Extend(bb.min), s.bounds.Extend(bb.max);
        s.colour.Merge(MeasureColour(b));
        s.points += b.Size();
        return {};
    }));
    return s;
}

// Pass 2: the samples the in-core render draws by global id.
struct Samples {
    std::array<std::vector<float>, 3> framing;  // FramingSampleIds' positions, in its order
    PointCloud guessSubsample;                  // NeighbourDistanceSubsample of the whole
    std::vector<std::uint64_t> radiusIds;       // DefaultRadiusSampleIds
    std::vector<Eigen::Vector3f> radiusQueries; // ... and their positions, in its order
    analysis::SurfaceSample surface;            // SampleSurface of the whole
    std::vector<std::uint64_t> histogram;       // points per slice of the longest axis
};

// Positions of the points named by `ids` (any order, repeats allowed) as they pass.
class IdGather {
public:
    explicit IdGather(std::span<const std::uint64_t> ids) : order_(ids.size()), ids_(ids.begin(), ids.end()) {
        std::iota(order_.begin(), order_.end(), std::size_t(0));
        std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return ids_[a] < ids_[b]; });
        position_.resize(ids.size());
    }
    void Visit(const PointCloud& block, std::uint64_t firstId) {
        while (next_ < order_.size() && ids_[order_[next_]] < firstId + block.Size()) {
            position_[order_[next_]] = block.Local(std::size_t(ids_[order_[next_]] - firstId));
            ++next_;
        }
    }
    const std::vector<Eigen::Vector3f>& Positions() const { return position_; }

private:
    std::vector<std::size_t> order_;
    std::vector<std::uint64_t> ids_;
    std::vector<Eigen::Vector3f> position_;
    std::size_t next_ = 0;
};

constexpr std::size_t kHistogramBins = 1 << 16;

int LongestAxis(const Bounds& b) {
    int axis = 0;
    b.Extent().maxCoeff(&axis);
    return axis;
}

std::size_t HistogramBin(float v, const Bounds& b, int axis) {
    const double extent = double(b.max[axis]) - double(b.min[axis]);
    if (!(extent > 0)) return 0;
    const double t = (double(v) - double(b.min[axis])) / extent;
    return std::size_t(std::clamp(t * double(kHistogramBins), 0.0, double(kHistogramBins - 1)));
}

Result<Samples> DrawSamples(InputPasses& in, const CloudSummary& c, bool wantSurface) {
    Samples s;
    const std::uint64_t n = c.points;
    const std::vector<std::uint64_t> framingIds = n < kFramingSampleMinimum ? std::vector<std::uint64_t>() : FramingSampleIds(n);
    const std::vector<std::uint64_t> radiusIds = index::DefaultRadiusSampleIds(n, index::kDefaultNormalSeed);
    IdGather framing(framingIds), radius(radiusIds);
    s.radiusIds = radiusIds;
    s.histogram.assign(kHistogramBins, 0);
    const int axis = LongestAxis(c.bounds);
    s.surface.origin = c.origin;
    LUCENT_TRY(in.Run("out of core: sampling", [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
        framing.Visit(b, firstId);
        radius.Visit(b, firstId);
        const PointCloud sub = index::NeighbourDistanceSubsample(b, std::size_t(n), firstId);
        s.guessSubsample.x.insert(s.guessSubsample.x.end(), sub.x.begin(), sub.x.end());
        s.guessSubsample.y.insert(s.guessSubsample.y.end(), sub.y.begin(), sub.y.end());
        s.guessSubsample.z.insert(s.guessSubsample.z.end(), sub.z.begin(), sub.z.end());
        if (wantSurface && b.HasNormals()) {
            const analysis::SurfaceSample part = analysis::CollectSurfaceSample(b, firstId, n);
            s.surface.position.insert(s.surface.position.end(), part.position.begin(), part.position.end());
            s.surface.normal.insert(s.surface.normal.end(), part.normal.begin(), part.normal.end());
        }
        const std::vector<float>& along = axis == 0 ? b.x : axis == 1 ? b.y : b.z;
        for (const float v : along) ++s.histogram[HistogramBin(v, c.bounds, axis)];
        return {};
    }));
    for (const Eigen::Vector3f& p : framing.Positions())
        for (int a = 0; a < 3; ++a) s.framing[std::size_t(a)].push_back(p[a]);
    s.radiusQueries = radius.Positions();
    if (wantSurface) analysis::WeighSurfaceSample(s.surface);
    return s;
}

// Pass 3: the 20-neighbour radius of the radius sample, as index::DefaultRadius finds it.
Result<double> DefaultRadiusOutOfCore(InputPasses& in, const CloudSummary& c, const Samples& s, int threads) {
    if (c.points <= index::kDefaultRadiusSamples)
        return Fail(fmt::format("out of core: {} points are too few to need it (give more --memory)", c.points));
    const double guess = index::GuessNeighbourDistanceFromSubsample(s.guessSubsample, std::size_t(c.points),
                                                                    index::kDefaultRadiusNeighbour, threads);
    const double cell = 2 * guess;
    const index::NearQueriesFilter filter(s.radiusQueries, cell);
    if (!filter.Valid())
        return Fail("out of core: the default radius's sample is too spread out to settle from its neighbourhoods "
                    "(give more --memory to render in core)");
    // The points the whole cloud's call keeps, in id order, with their ids: each query is
    // one of them (it lies in its own block).
    PointCloud near;
    near.origin = c.origin;
    std::vector<std::uint64_t> nearIds;
    LUCENT_TRY(in.Run("out of core: radius sample", [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
        for (std::size_t i = 0; i < b.Size(); ++i)
            if (filter.Keeps(b.x[i], b.y[i], b.z[i])) {
                near.x.push_back(b.x[i]), near.y.push_back(b.y[i]), near.z.push_back(b.z[i]);
                nearIds.push_back(firstId + i);
            }
        return {};
    }));
    std::vector<std::uint32_t> queries;
    queries.reserve(s.radiusIds.size());
    for (const std::uint64_t id : s.radiusIds) {
        const auto at = std::lower_bound(nearIds.begin(), nearIds.end(), id);
        if (at == nearIds.end() || *at != id) return Fail("out of core: a radius query fell outside its own block");
        queries.push_back(std::uint32_t(at - nearIds.begin()));
    }
    const auto median = index::MedianKthDistanceNearQueries(near, queries, index::kDefaultRadiusNeighbour, cell, threads);
    if (!median)
        return Fail("out of core: the default radius's sample is too spread out to settle from its neighbourhoods "
                    "(give more --memory to render in core)");
    return *median;
}

}  // namespace

std::string Describe(const MemoryPlan& p) {
    return fmt::format("memory: {} points, in core about {}, out of core at least {}, budget {}: {}", p.points,
                       FormatBytes(p.inCoreBytes), FormatBytes(p.outOfCoreBytes), FormatBytes(p.budget),
                       p.outOfCore ? "out of core" : "in core");
}

Result<MemoryPlan> PlanRenderMemory(std::span<const std::filesystem::path> inputs, const RenderRequest& r,
                                    std::uint64_t budget, bool force) {
    MemoryPlan plan;
    plan.budget = budget;
    plan.points = EstimatePointCount(inputs);
    const std::uint64_t pixels = std::uint64_t(r.width) * std::uint64_t(r.height);
    plan.inCoreBytes = InCoreRenderBytes(plan.points, pixels, false);
    // The per-point arrays, the sums, the fixed part, and room for a small tile or group.
    plan.outOfCoreBytes = 6 * plan.points + 16 * pixels + kFixedBytes + kMinimumWorkingBytes;
    plan.outOfCore = force || plan.inCoreBytes > budget;
    if (!plan.outOfCore) return plan;
    if (plan.outOfCoreBytes > budget)
        return Fail(fmt::format("memory: {} points at {}x{} need at least {} out of core (about {} in core); --memory is {}",
                                plan.points, r.width, r.height, FormatBytes(plan.outOfCoreBytes),
                                FormatBytes(plan.inCoreBytes), FormatBytes(budget)));
    if (const std::string scope = OutOfScope(inputs, r); !scope.empty())
        return Fail(fmt::format("memory: {} points need about {} in core, above --memory {}; rendering out of core "
                                "takes {} today",
                                plan.points, FormatBytes(plan.inCoreBytes), FormatBytes(budget), scope));
    return plan;
}

Result<RenderResult> RenderOutOfCore(const std::filesystem::path& input, const RenderRequest& request,
                                     const MemoryPlan& plan, const JobControl& job) {
    LUCENT_TRY(Validate(request));
    if (const std::string scope = OutOfScope({&input, 1}, request); !scope.empty())
        return Fail("out of core: takes " + scope + " today");
    const auto start = std::chrono::steady_clock::now();
    const int threads = request.threads;
    InputPasses in(input, job);
    auto summary = Summarise(in);
    if (!summary) return Fail(summary.error());
    const CloudSummary& c = *summary;
    if (c.points == 0) return Fail(input.string() + ": no points to render");

    // Normals, up and orientations as PrepareCloud has them.
    const bool lightNeedsOrientations =
        analysis::SceneLightNeedsOrientations(request.light.sceneName) || request.viewFrom.has_value();
    if ((request.shading || request.upRule == UpRule::Auto || lightNeedsOrientations) && !c.hasNormals)
        return Fail(input.string() + ": out of core needs normals in the file (lucent normals writes them)");
    const std::optional<Eigen::Vector3d> givenUp =
        request.up ? std::optional<Eigen::Vector3d>(request.up->normalized()) : std::nullopt;
    const bool wantSurface = (!givenUp || lightNeedsOrientations) && c.hasNormals;
    auto samples = DrawSamples(in, c, wantSurface);
    if (!samples) return Fail(samples.error());

    PreparedCloud meta;  // no points: up, orientations and colour for the shared steps
    meta.cloud.origin = c.origin;
    meta.cloud.crs = c.crs;
    if (wantSurface) {
        analysis::OrientationOptions o;
        o.givenUp = givenUp;
        meta.orientations = analysis::AnalyseOrientations(samples->surface, o);
    }
    if (givenUp) {
        meta.up = *givenUp;
    } else if (meta.orientations) {
        meta.up = meta.orientations->up;
        job.Note(fmt::format("up {} (auto: {}; --up to override)", analysis::FormatDirection(meta.up), meta.orientations->upReason));
    } else {
        meta.up = analysis::UpConvention{}.up;
    }
    // Colour: the scene's rules for one input (a constant column set aside), then rgb or grey.
    ColourStats stats = c.colour;
    if (!request.colour && stats.hasRgb && !stats.RgbVaries()) {
        job.Warn(fmt::format("{}: {}: colouring by {} (--color to choose)", input.string(), ConstantColumnsNote(stats),
                             Name(DefaultColourMode([&] { ColourStats s = stats; s.hasRgb = false; return s; }()))));
        stats.hasRgb = false;
    }
    meta.colour = request.colour.value_or(DefaultColourMode(stats));
    if (meta.colour == ColourMode::Rgb && !stats.hasRgb) return Fail(input.string() + ": no colour to render by (--color)");
    if (meta.colour != ColourMode::Rgb && meta.colour != ColourMode::Uniform)
        return Fail(fmt::format("out of core: colours by rgb or uniform grey today; {} would colour by {} (--color uniform)",
                                input.string(), Name(meta.colour)));

    RenderResult result;
    RenderReport& report = result.report;
    report.resolved = request;
    report.resolved.up = meta.up;
    report.up = meta.up;
    report.unit = figures::LinearUnitOf(c.crs);
    report.crsKnown = !c.crs.Empty();
    // Map scales and the camera as PrepareRender has them.
    if (request.scale) {
        report.resolved.dpi = request.dpi.value_or(300.0);
        report.resolved.orthoHeight = figures::WorldPerPixelAtScale(*request.scale, *report.resolved.dpi, report.unit) * request.height;
    } else if (request.metresPerPixel) {
        report.resolved.orthoHeight = *request.metresPerPixel / report.unit.metres * request.height;
    }
    const Bounds framing = c.points < kFramingSampleMinimum ? c.bounds : FramingBoundsOfSample(samples->framing);
    report.camera = ResolveCamera(report.resolved, framing, c.origin, meta.orientations ? &*meta.orientations : nullptr);
    LUCENT_TRY(ResolveNamedLight(meta, report.camera, report.resolved.light));
    const RenderRequest& r = report.resolved;
    report.points = std::size_t(c.points);
    report.colour = meta.colour;
    report.lightWorld = shading::WorldLightDirection(r.light, report.camera);

    // The density estimate, tile by tile, when an opacity asks for it.
    const std::optional<double> target = r.inputOpacity.size() == 1 ? std::optional<double>(r.inputOpacity[0]) : r.opacity;
    const std::uint64_t pixels = std::uint64_t(r.width) * std::uint64_t(r.height);
    const std::uint64_t reserved = 6 * c.points + 16 * pixels + kFixedBytes;
    const std::uint64_t working = plan.budget > reserved ? plan.budget - reserved : 0;
    std::vector<float> area;
    spbr::PointSizeTally tally;
    int tiles = 0, tilePasses = 0;
    if (target) {
        auto r20 = DefaultRadiusOutOfCore(in, c, *samples, threads);
        if (!r20) return Fail(r20.error());
        const double radius = spbr::AreaRadius(*r20, double(c.bounds.Extent().maxCoeff()), kAreaNeighbours);
        area.assign(std::size_t(c.points), 0.f);
        const int axis = LongestAxis(c.bounds);
        const double lo = double(c.bounds.min[axis]);
        const double inv = 1.0 / radius;
        const auto cellOf = [&](float v, std::int64_t cells) {
            return std::clamp<std::int64_t>(std::int64_t(std::floor((double(v) - lo) * inv)), 0, cells - 1);
        };
        const std::int64_t cells = std::int64_t(std::floor((double(c.bounds.max[axis]) - lo) * inv)) + 1;
        // Points per cell along the axis, bounded above from the histogram's bins.
        const auto pointsIn = [&](std::int64_t c0, std::int64_t c1) {  // cells [c0, c1)
            c0 = std::max<std::int64_t>(c0, 0), c1 = std::min(c1, cells);
            if (c1 <= c0) return std::uint64_t(0);
            const float v0 = float(lo + double(c0) * radius), v1 = float(lo + double(c1) * radius);
            std::uint64_t sum = 0;
            for (std::size_t b = HistogramBin(v0, c.bounds, axis); b <= HistogramBin(v1, c.bounds, axis); ++b) sum += samples->histogram[b];
            return sum;
        };
        const std::uint64_t maxTilePoints = std::max<std::uint64_t>(1, std::uint64_t(double(working) / kTilePointBytes));
        std::int64_t c0 = 0;
        const std::optional<double> groupTarget[1] = {target};
        while (c0 < cells) {
            // The widest slab [c0, c1) whose points with a one-cell halo fit.
            std::int64_t c1 = c0 + 1;
            if (pointsIn(c0 - 1, c1 + 1) > maxTilePoints)
                return Fail(fmt::format("out of core: one slab of the density grid holds more points than --memory {} "
                                        "allows; give more memory", FormatBytes(plan.budget)));
            for (std::int64_t step = 1; c1 < cells;) {
                const std::int64_t next = std::min(cells, c1 + step);
                if (pointsIn(c0 - 1, next + 1) <= maxTilePoints) c1 = next, step *= 2;
                else if (step == 1) break;
                else step = 1;  // restart doubling from the current end
            }
            ++tiles;
            std::int64_t halo = 1;
            for (bool settled = false; !settled;) {
                ++tilePasses;
                const std::int64_t h0 = c0 - halo, h1 = c1 + halo;  // loaded cells [h0, h1)
                PointCloud tile;
                tile.origin = c.origin;
                std::vector<std::uint64_t> ids;
                LUCENT_TRY(in.Run(fmt::format("out of core: density, tile {}", tiles),
                                [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
                                    const std::vector<float>& along = axis == 0 ? b.x : axis == 1 ? b.y : b.z;
                                    for (std::size_t i = 0; i < b.Size(); ++i) {
                                        const std::int64_t k = cellOf(along[i], cells);
                                        if (k < h0 || k >= h1) continue;
                                        tile.x.push_back(b.x[i]), tile.y.push_back(b.y[i]), tile.z.push_back(b.z[i]);
                                        ids.push_back(firstId + i);
                                    }
                                    return {};
                                }));
                if (tile.Size() == 0) break;
                auto grid = index::NeighbourGrid::Build(tile, radius, threads, {}, job.cancel, &c.bounds);
                if (!grid) return Fail("out of core: density grid: " + grid.error());
                // The loaded slab's edges; none where it reaches the cloud's end.
                const double lowEdge = h0 > 0 ? lo + double(h0) * radius : -std::numeric_limits<double>::infinity();
                const double highEdge = h1 < cells ? lo + double(h1) * radius : std::numeric_limits<double>::infinity();
                std::vector<float> tileArea(tile.Size(), 0.f);
                const std::vector<float>& tileAxis = axis == 0 ? tile.x : axis == 1 ? tile.y : tile.z;
                double shortfall = 0;  // how far the widest unsettled neighbourhood reached past the slab
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads()) reduction(max : shortfall)
                {
                    std::vector<index::Neighbour> found;
#pragma omp for schedule(dynamic, 1024)
                    for (std::size_t cell = 0; cell < grid->CellCount(); ++cell) {
                        const index::CellCoord coord = grid->Coord(cell);
                        const std::int64_t k = axis == 0 ? coord.x : axis == 1 ? coord.y : coord.z;
                        if (k < c0 || k >= c1) continue;  // a halo cell: its own tile estimates it
                        const spbr::CellAreaEstimate e = spbr::EstimateCellArea(*grid, tile, cell, radius, found);
                        if (e.nearest > 0) {
                            const float p = tileAxis[grid->OriginalIndex(grid->CellBegin(cell))];
                            const double room = std::min(double(p) - lowEdge, highEdge - double(p)) * (1 - 1e-6);
                            if (!(e.nearest < room)) shortfall = std::max(shortfall, std::isfinite(e.nearest) ? e.nearest - room : 1e300);
                        }
                        for (std::uint32_t s = grid->CellBegin(cell); s < grid->CellBegin(cell + 1); ++s)
                            tileArea[grid->OriginalIndex(s)] = e.area;
                    }
                }
                if (shortfall > 0 && (h0 > 0 || h1 < cells)) {
                    // A sparse cell's 16 nearest reach past the slab: load a wider halo.
                    halo = std::isfinite(shortfall) && shortfall < 1e299 ? halo + std::int64_t(std::ceil(shortfall * inv)) + 1 : cells;
                    continue;
                }
                for (std::size_t i = 0; i < tile.Size(); ++i)
                    if (tileArea[i] != 0.f) area[std::size_t(ids[i])] = tileArea[i];
                tally.Add(spbr::TallyPointSizes(tile, tileArea, {}, groupTarget, report.camera, threads));
                settled = true;
            }
            c0 = c1;
        }
        job.Note(fmt::format("out of core: density in {} tiles ({} passes), radius {:.4g}", tiles, tilePasses, radius));
    }

    // Point size and s as PrepareRender chooses them.
    report.pointSizePx = r.pointSizePx.value_or(1.0);
    if (r.crossSection) {
        report.pointSizePx = spbr::PointSizeOfCrossSection(report.camera, *r.crossSection);
    } else if (!r.pointSizePx && target) {
        const spbr::PointSizeChoice choice = spbr::ChoosePointSize(tally, 0.01);
        report.pointSizePx = choice.pointSizePx;
        job.Note(fmt::format("point size {} px (auto; --point-size to override)", report.pointSizePx));
    }
    const spbr::FrameSettings frame = MakeFrameSettings(
        r, report.camera, r.crossSection.value_or(spbr::DefaultCrossSection(report.camera, report.pointSizePx)));
    report.crossSection = frame.crossSection;

    // Multiplicities by global id (the area is then let go).
    std::vector<std::uint16_t> multiplicity;
    if (target) {
        spbr::OpacityOptions o;
        o.crossSection = frame.crossSection, o.repeat = r.repeat, o.seed = r.seed, o.opacity = *target;
        auto m = spbr::MultiplicitiesForOpacity(area, o);
        if (!m) return Fail(m.error());
        report.meanMultiplicity = m->mean;
        multiplicity = std::move(m->perPoint);
        std::vector<float>().swap(area);
    } else {
        multiplicity.assign(std::size_t(c.points), 1);
    }

    // Groups of subsets whose points fit: the widest power-of-two split that does.
    const auto drawnIn = [&](std::uint64_t id, int b, int e) {
        const int m = multiplicity[std::size_t(id)];
        if (m == 0) return false;
        if (m >= r.repeat) return true;
        const int f = int(spbr::FirstSubsetOf(r.seed, id, r.repeat));
        // [f, f + m) mod L_R meets [b, e)
        const int end = f + m;
        const bool direct = f < e && end > b;
        const bool wrapped = end > r.repeat && end - r.repeat > b;
        return direct || wrapped;
    };
    const std::uint64_t maxGroupPoints = std::max<std::uint64_t>(1, std::uint64_t(double(working) / kGroupPointBytes));
    int groups = 1;
    for (;; groups *= 2) {
        std::uint64_t largest = 0;
        for (int g = 0; g < groups && largest <= maxGroupPoints; ++g) {
            const int b = r.repeat * g / groups, e = r.repeat * (g + 1) / groups;
            std::uint64_t count = 0;
#pragma omp parallel for reduction(+ : count) schedule(static)
            for (std::uint64_t id = 0; id < c.points; ++id) count += drawnIn(id, b, e);
            largest = std::max(largest, count);
        }
        if (largest <= maxGroupPoints) break;
        if (groups >= r.repeat)
            return Fail(fmt::format("out of core: one subset holds more points than --memory {} allows; give more memory",
                                    FormatBytes(plan.budget)));
    }
    groups = std::min(groups, r.repeat);

    spbr::SubsetSums total(r.width, r.height, r.repeat);
    for (int g = 0; g < groups; ++g) {
        const int b = r.repeat * g / groups, e = r.repeat * (g + 1) / groups;
        PointCloud points;
        points.origin = c.origin;
        std::vector<std::uint64_t> ids;
        std::vector<std::uint16_t> m;
        const bool normals = c.hasNormals;
        const bool colour = meta.colour == ColourMode::Rgb;
        LUCENT_TRY(in.Run(fmt::format("out of core: subsets {}-{}", b, e - 1),
                        [&](const PointCloud& block, std::uint64_t firstId) -> Result<void> {
                            for (std::size_t i = 0; i < block.Size(); ++i) {
                                const std::uint64_t id = firstId + i;
                                if (!drawnIn(id, b, e)) continue;
                                points.x.push_back(block.x[i]), points.y.push_back(block.y[i]), points.z.push_back(block.z[i]);
                                points.rgba.push_back(colour ? block.rgba[i] : PackRgb(200, 200, 200));
                                if (normals) points.nx.push_back(block.nx[i]), points.ny.push_back(block.ny[i]), points.nz.push_back(block.nz[i]);
                                ids.push_back(id);
                                m.push_back(multiplicity[std::size_t(id)]);
                            }
                            return {};
                        }));
        spbr::SplatBufferPart part;
        part.ids = ids;
        part.mortonBounds = c.bounds;
        part.subsetBegin = b, part.subsetEnd = e;
        spbr::SplatBuffer buffer = spbr::BuildSplatBuffer(points, m, r.repeat, r.seed, {}, part, job.cancel);
        if (IsCancelled(job.cancel)) return Fail("cancelled");
        points = PointCloud(), std::vector<std::uint64_t>().swap(ids), std::vector<std::uint16_t>().swap(m);
        render_cpu::StochasticRenderer renderer(buffer);
        renderer.Begin(frame);
        renderer.RenderSubsets(b, e - b, job.progress, job.cancel);
        if (IsCancelled(job.cancel)) return Fail("cancelled");
        LUCENT_TRY(total.Add(renderer.Sums()));
        report.storedSplats += buffer.splats.size();
        report.draws += renderer.Stats().draws;
        report.bufferBytes = std::max(report.bufferBytes, buffer.MemoryBytes());
    }
    job.Note(fmt::format("out of core: {} group{} of subsets; {} passes over the file; peak anonymous memory {} "
                         "(resident {}, file pages included)",
                         groups, groups == 1 ? "" : "s", in.Count(), FormatBytes(in.PeakAnonymous()), FormatBytes(PeakResidentBytes())));
    result.image = spbr::Resolve(total, r.background, threads);
    report.renderer = "cpu";
    report.secondsPrepare = SecondsSince(start);
    DrawOverlays(result.image, r, report);
    return result;
}

}  // namespace lucent::pipelines
