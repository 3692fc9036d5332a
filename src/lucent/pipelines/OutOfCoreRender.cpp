#include "lucent/pipelines/OutOfCoreRender.h"

#include <algorithm>
#include <bit>
#include <functional>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/analysis/SceneLights.h"
#include "lucent/analysis/SurfaceSample.h"
#include "lucent/analysis/UpDirection.h"
#include "lucent/core/Random.h"
#include "lucent/index/NeighbourGrid.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/MappedFile.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/TemporaryFile.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/NormalsFirst.h"
#include "lucent/pipelines/DrawExchange.h"
#include "lucent/pipelines/OutOfCorePasses.h"
#include "lucent/pipelines/Scene.h"
#include "lucent/pipelines/SplatSpill.h"
#include "lucent/pipelines/TiledPrint.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/render_cpu/LayerRasterizer.h"
#include "lucent/render_cpu/TiledRasterizer.h"
#include "lucent/spbr/OpacityControl.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/spbr/SubsetSums.h"

namespace lucent::pipelines {
namespace {

// Bytes per point of the working sets, for sizing tiles and groups: a tile point holds
// its position and id (20) and its grid entry with the build's sort (34); a group point
// its copy (28), id and multiplicity (10) and its splat (28), with the build's sort.
constexpr double kTilePointBytes = 64;
constexpr double kGroupPointBytes = 100;
constexpr int kAreaNeighbours = 64;  // EstimateAreaPerPoint's default
// A group read from the spill holds its splats (28 bytes a point) and, per thread, the
// Morton sort's scratch for its largest bucket (spbr::SortBucketsByMorton).
constexpr double kSortScratchPointBytes = 52;
// The renderer bins each batch of draws into tiles: 32 bytes a record, about one
// record per splat of the batch (a few more where squares cross tile edges).
constexpr double kBinnedDrawBytes = 36;
// The spill's write buffers, and the room it leaves on the disk.
constexpr std::uint64_t kSpillBufferBytes = std::uint64_t(256) << 20;
constexpr std::uint64_t kSpillDiskMargin = std::uint64_t(256) << 20;

// A pixel's sums (colour and coverage), with the photo's weight where there is one; the
// fitted photo itself (three floats a pixel).
std::uint64_t SumBytesPerPixel(const RenderRequest& r) { return r.bgImage.empty() ? 16 : 20; }
std::uint64_t PhotoBytesPerPixel(const RenderRequest& r) { return r.bgImage.empty() ? 0 : 12; }
// The pixels of a frame: the image's, or a print's tile's (one at a time).
std::uint64_t FramePixels(const RenderRequest& r) {
    return r.tileSize ? std::uint64_t(*r.tileSize) * std::uint64_t(*r.tileSize) : std::uint64_t(r.width) * std::uint64_t(r.height);
}
// A print's two bands of 8-bit rows (one compressed while the next is drawn).
std::uint64_t BandBytes(const RenderRequest& r) {
    return r.tileSize ? 2 * 3 * std::uint64_t(r.width) * std::uint64_t(std::min(*r.tileSize, r.height)) : 0;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// What the out-of-core render cannot do yet; empty when it can.
std::string OutOfScope(std::span<const std::filesystem::path> inputs, const RenderRequest& r) {
    if (std::string input = StreamableInputs(inputs); !input.empty()) return input;
    if (r.edges.enabled) return "no --edges";
    if (r.opacityBy || r.inputOpacity.size() > 1) return "one target opacity for every point (no --opacity-by)";
    if (r.backend != Backend::Cpu) return "the CPU back end";
    return {};
}

}  // namespace

// The records StreamedShareScope peeks at (a LAZ chunk's worth).
constexpr std::uint64_t kPeekRecords = 50000;

Result<std::string> StreamedShareScope(std::span<const std::filesystem::path> inputs, const RenderRequest& request) {
    if (std::string scope = OutOfScope(inputs, request); !scope.empty()) return scope;
    if (inputs.size() > 1) return std::string("one input file");
    if (request.clip.Active()) return std::string("no clip");
    if (request.tileSize) return std::string("an image of one tile (no print tiles)");
    if (auto opened = io::MappedFile::Open(inputs[0]); !opened) return Fail(opened.error());
    // The first block tells the columns (every block has the same ones): the positions
    // and normals only, so a LAS/LAZ file's colour depth need not be settled.
    io::ReadOptions peek;
    peek.fields = io::PointFields::None();
    peek.fields.normals = true;
    peek.endRecord = kPeekRecords;
    bool normals = false;
    auto peeked = io::StreamPointCloud(inputs[0], peek, [&](const PointCloud& block, std::uint64_t) -> Result<void> {
        normals = block.HasNormals();
        return Fail("peeked");
    });
    if (peeked) return std::string("points in the file");
    if (!normals && RenderReadsNormals(request)) return std::string(kScopeNormalsInFile);
    return std::string();
}

Result<MemoryPlan> PlanRenderMemory(std::span<const std::filesystem::path> inputs, const RenderRequest& r,
                                    std::uint64_t budget, bool force) {
    MemoryPlan plan;
    plan.budget = budget;
    plan.points = EstimatePointCount(inputs);
    // A print in tiles holds one tile's sums at a time.
    const std::uint64_t pixels = FramePixels(r);
    plan.inCoreBytes = InCoreRenderBytes(plan.points, pixels, false);
    // The per-point arrays, the sums, the fixed part, and room for a small tile or group.
    // A clip keeps each kept point's id (8 bytes).
    const std::uint64_t perPoint = 6 + (r.clip.Active() ? 8 : 0);
    plan.outOfCoreBytes = perPoint * plan.points + (3 * SumBytesPerPixel(r) + PhotoBytesPerPixel(r)) * pixels +
                          BandBytes(r) + kOutOfCoreFixedBytes + kOutOfCoreMinimumWorkingBytes;
    return DecideMemoryPlan(plan, force, fmt::format("{} points at {}x{}", plan.points, r.width, r.height),
                            OutOfScope(inputs, r));
}

Result<RenderResult> RenderOutOfCore(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                     const MemoryPlan& plan, const JobControl& job) {
    // One input without normals gets them first, as `lucent normals` writes them (several
    // would need the normals of the merged scene: the share below says they are missing).
    const Result<bool> normalsFirst = NeedsNormalsFirst(inputs, request);
    if (!normalsFirst) return Fail(normalsFirst.error());
    if (*normalsFirst)
        return WithNormalsFirstReturning(inputs[0], request, plan, job, [&](const std::filesystem::path& withNormals) {
            return RenderOutOfCore(withNormals, request, plan, job);
        });
    auto share = RenderOutOfCoreShare(inputs, request, plan, {0, request.repeat}, job);
    if (!share) return Fail(share.error());
    RenderResult result{spbr::Resolve(share->sums, share->report.resolved.background, request.threads, share->photo.get()),
                        share->report};
    DrawOverlays(result.image, result.report.resolved, result.report);
    return result;
}

namespace {

// Where RenderOutOfCoreTiledPrint writes its tiles, and its report.
struct PrintTo {
    const std::filesystem::path& png;
    const std::function<Result<void>(const RenderReport&)>& beforeRendering;
    TiledPrintReport report;
};

// RenderOutOfCoreShare, or with `print` the whole print written tile by tile (empty sums).
Result<ShareResult> RenderOutOfCoreParts(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                         const MemoryPlan& plan, SubsetShare share, const JobControl& job,
                                         const RankGroup* ranks, PrintTo* print) {
    LUCENT_TRY(Validate(request));
    if (request.tileSize && !print) return Fail("tile_size: a tiled print streams to a PNG file (RenderOutOfCoreTiledPrint)");
    if (print && ranks) return Fail("tile_size: a print in tiles runs as one process");
    if (ranks && inputs.size() > 1) return Fail("out of core: several inputs run as one process today (not on ranks)");
    const std::filesystem::path& input = inputs[0];  // the one errors name, as in core
    if (const std::string scope = OutOfScope(inputs, request); !scope.empty())
        return Fail("out of core: takes " + scope + " today");
    if (share.end <= 0) share = {0, request.repeat};
    const bool wholeRender = share.begin == 0 && share.end == request.repeat;
    // The records, counted (a text file's by its first pass, which the passes make anyway);
    // ranks read their own records for the count and samples (a small file: all of it).
    const Result<std::uint64_t> recordCount = CountRecords(inputs, job, ranks);  // agreed on ranks
    if (!recordCount) return Fail(recordCount.error());
    const std::uint64_t records = *recordCount;
    const bool split = SplitsAcrossRanks(records, ranks);
    ShareResult result;
    // The photo first: a bad one fails before the passes. Only its fitted pixels are
    // kept, or for a print the photo itself (each tile fits its own region).
    std::optional<PhotoBackground> photoSource;
    if (!request.bgImage.empty()) {
        auto photo = PhotoBackground::Load(request.bgImage, request.bgFit, request.bgDim, request.background, request.width,
                                           request.height);
        if (!photo) return Fail(photo.error());
        if (print) photoSource = std::move(*photo);
        else result.photo = std::make_shared<const ImageRGB>(photo->Region(0, 0, request.width, request.height, request.threads));
    }
    const auto nothingToDraw = [&] {  // more parts than subsets
        result.sums = EmptySums(request);
        return result;
    };
    if (share.begin >= share.end && !split) return nothingToDraw();
    const auto start = std::chrono::steady_clock::now();
    const int threads = request.threads;
    // Only the columns the render uses, as the in-core render reads them (LoadSceneFor).
    InputPasses in(inputs, job, FieldsToRender(request));
    if (request.clip.Active()) {
        // The ranks' split numbers the finite points of each rank's records, not the kept ones.
        if (split) return Fail("out of core: a clip runs as one process today (not on ranks)");
        LUCENT_TRY(ValidateClip(request.clip));
        in.Clip(request.clip);  // the passes see the kept points only, as the in-core analysis does
    }
    // Normals, up and orientations as PrepareCloud has them.
    const bool lightNeedsOrientations =
        analysis::SceneLightNeedsOrientations(request.light.sceneName) || request.viewFrom.has_value();
    const std::optional<Eigen::Vector3d> givenUp =
        request.up ? std::optional<Eigen::Vector3d>(request.up->normalized()) : std::nullopt;
    // The density's passes read the positions only: kept in a temporary file by the
    // first pass where the disk has room for them.
    const bool density = request.inputOpacity.size() == 1 || request.opacity.has_value();
    const Result<void> kept = density ? KeepPositionsWhereRoom(in, plan, job) : Result<void>();
    LUCENT_TRY(split ? ranks->Agree(kept) : kept);
    // The count, bounds and samples in one pass; the density's histogram comes with the
    // radius sample's pass.
    const bool surfaceSample = !givenUp || lightNeedsOrientations;
    auto passed = split ? SummariseAndSampleOnRanks(in, records, surfaceSample, *ranks, plan.tempFolder)
                        : SummariseAndSample(in, records, surfaceSample, false);
    if (!passed) return Fail(passed.error());
    // As the in-core render says it (on ranks: the sum of what each rank's records dropped).
    std::uint64_t dropped = in.Dropped();
    if (split) ranks->SumAll(std::span(&dropped, 1));
    if (dropped) job.Warn(fmt::format("dropped {} points with NaN or infinite coordinates", dropped));
    if (split)
        job.Note(fmt::format("out of core on {} ranks: each counted and sampled about {} of the {} records{}", ranks->Count(),
                             records / std::uint64_t(ranks->Count()), records,
                             in.PositionsKept() ? ", then the positions were shared" : ""));
    // The collective steps below (the radius, the density's tiles) agree on every rank's
    // outcome first, so no rank waits for one that failed.
    const auto agreed = [&](const Result<void>& local) { return split ? ranks->Agree(local) : local; };
    const CloudSummary& c = passed->first;
    Samples* samples = &passed->second;
    if (request.clip.Active()) {
        if (c.points == 0) return Fail(NothingKeptMessage(request.clip, std::size_t(in.Clipped())));
        job.Note(fmt::format("clip: kept {} of {} points", c.points, c.points + in.Clipped()));
    }
    if (c.points == 0) return Fail(input.string() + ": no points to render");
    // What a point's subsets and draws are keyed on: its finite id, where a clip numbered
    // the kept points apart.
    const std::span<const std::uint64_t> globalIds = in.GlobalIds();
    const auto keyOf = [&](std::uint64_t id) { return globalIds.empty() ? id : globalIds[std::size_t(id)]; };
    if (RenderReadsNormals(request) && !c.hasNormals)
        return Fail(input.string() + ": out of core needs normals in the file (lucent normals writes them)");
    const bool wantSurface = (!givenUp || lightNeedsOrientations) && c.hasNormals;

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
    // Several inputs follow them only where every input has the same default and no
    // constant column (LoadScene would colour each by its own mode, or set one's aside).
    if (!request.colour && inputs.size() > 1) {
        const std::vector<ColourStats>& each = in.InputColours();
        for (std::size_t k = 0; k < each.size(); ++k)
            if (DefaultColourMode(each[k]) != DefaultColourMode(each[0]) || !ConstantColumnsNote(each[k]).empty())
                return Fail(fmt::format("out of core: several inputs take --color today where their default colours "
                                        "differ or a column is constant ({} would colour by {}{})",
                                        inputs[k].string(), Name(DefaultColourMode(each[k])),
                                        ConstantColumnsNote(each[k]).empty() ? "" : ": " + ConstantColumnsNote(each[k])));
    }
    ColourStats stats = c.colour;
    if (!request.colour && stats.hasRgb && !stats.RgbVaries()) {
        job.Warn(fmt::format("{}: {}: colouring by {} (--color to choose)", input.string(), ConstantColumnsNote(stats),
                             Name(DefaultColourMode([&] { ColourStats s = stats; s.hasRgb = false; return s; }()))));
        stats.hasRgb = false;
    }
    meta.colour = request.colour.value_or(DefaultColourMode(stats));
    if (meta.colour == ColourMode::Rgb && !stats.hasRgb) return Fail(input.string() + ": no colour to render by (--color)");
    if (meta.colour == ColourMode::Intensity && !stats.hasIntensity)
        return Fail(input.string() + ": no intensity column to colour by");
    // The passes colour every block as they read it: by its own classes, or on the ramp
    // the in-core render stretches over the whole cloud (from the same sample by id).
    if (meta.colour != ColourMode::Rgb && meta.colour != ColourMode::Uniform)
        in.ColourBlocks(meta.colour, ColourRangeOfSamples(*samples, meta.colour, meta.up), meta.up);
    const bool ownColours = meta.colour != ColourMode::Uniform;  // the blocks' rgba, else grey

    RenderReport& report = result.report;
    report = StartReport(request, meta.up, c.crs, job);
    const Bounds framing = c.points < kFramingSampleMinimum ? c.bounds : FramingBoundsOfSample(samples->framing);
    report.camera = ResolveCamera(report.resolved, framing, c.origin, meta.orientations ? &*meta.orientations : nullptr);
    LUCENT_TRY(ResolveNamedLight(meta, report.camera, report.resolved.light));
    const RenderRequest& r = report.resolved;
    report.points = std::size_t(c.points);
    report.colour = meta.colour;
    report.clippedPoints = std::size_t(in.Clipped());
    report.lightWorld = shading::WorldLightDirection(r.light, report.camera);
    const camera::Camera sizing = PreviewCamera(r, report.camera);  // s and the auto point size (a print's preview)

    // The density estimate, tile by tile, when an opacity asks for it.
    const std::optional<double> target = r.inputOpacity.size() == 1 ? std::optional<double>(r.inputOpacity[0]) : r.opacity;
    const std::uint64_t pixels = FramePixels(r);
    const std::uint64_t idBytes = 8 * std::uint64_t(globalIds.size());
    const std::uint64_t reserved = 6 * c.points + idBytes + (16 + PhotoBytesPerPixel(r)) * pixels + kOutOfCoreFixedBytes;
    const std::uint64_t working = plan.budget > reserved ? plan.budget - reserved : 0;
    std::vector<float> area;
    spbr::PointSizeTally tally;
    int tiles = 0, tilePasses = 0;
    if (target) {
        auto r20 = DefaultRadiusOutOfCore(in, c, *samples, threads);
        LUCENT_TRY(agreed(r20 ? Result<void>() : Result<void>(Fail(r20.error()))));
        const double radius = spbr::AreaRadius(*r20, double(c.bounds.Extent().maxCoeff()), kAreaNeighbours);
        area.assign(std::size_t(c.points), 0.f);
        const int axis = LongestAxis(c.bounds);
        const SlabGrid slabGrid(c.bounds, axis, radius);
        const std::int64_t cells = slabGrid.Cells();
        std::uint64_t maxTilePoints = std::max<std::uint64_t>(1, std::uint64_t(double(working) / kTilePointBytes));
        // On ranks, tiles of about a rank's share of the points (each rank estimates every
        // P-th), where the cloud's slabs allow it.
        Result<std::vector<std::pair<std::int64_t, std::int64_t>>> slabs = Fail("unplanned");
        if (split) {
            // Every rank plans the same slabs: the smallest budget's (budgets differ by node).
            const std::vector<std::uint64_t> each = GatherAllOf<std::uint64_t>(*ranks, std::span(&maxTilePoints, 1));
            maxTilePoints = *std::min_element(each.begin(), each.end());
            const std::uint64_t rankPoints = (c.points + std::uint64_t(ranks->Count()) - 1) / std::uint64_t(ranks->Count());
            if (rankPoints < maxTilePoints) slabs = slabGrid.Plan(samples->histogram, c.bounds, 1, rankPoints);
            if (slabs) maxTilePoints = rankPoints;
        }
        if (!slabs) slabs = slabGrid.Plan(samples->histogram, c.bounds, 1, maxTilePoints);
        if (!slabs)
            return Fail(fmt::format("out of core: density: {} (--memory {}); give more memory", slabs.error(),
                                    FormatBytes(plan.budget)));
        const std::optional<double> groupTarget[1] = {target};
        // The halo a tile needed is where the next one starts (the same scan, the same
        // sparse cells), where it fits: each too narrow a halo costs a pass.
        std::int64_t neededHalo = 1, plannedHalo = 1;  // the tiles left are planned for plannedHalo
        const auto estimateTiles = [&]() -> Result<void> {
            for (std::size_t t = 0; t < slabs->size(); ++t) {
                if (split && int(t % std::size_t(ranks->Count())) != ranks->Rank()) continue;  // another rank's tile
                const auto [c0, c1] = (*slabs)[t];
                ++tiles;
                std::int64_t halo = neededHalo;
                if (halo > plannedHalo && slabGrid.PointsIn(samples->histogram, c.bounds, c0 - halo, c1 + halo) > maxTilePoints)
                    halo = plannedHalo;
                for (bool settled = false; !settled;) {
                    ++tilePasses;
                    const std::int64_t h0 = c0 - halo, h1 = c1 + halo;  // loaded cells [h0, h1)
                    auto slab = LoadSlab(in, slabGrid, h0, h1, fmt::format("out of core: density, tile {}", tiles),
                                         slabGrid.PointsIn(samples->histogram, c.bounds, h0, h1));
                    if (!slab) return Fail(slab.error());
                    const PointCloud& tile = slab->points;
                    const std::vector<std::uint64_t>& ids = slab->ids;
                    if (tile.Size() == 0) break;
                    auto grid = index::NeighbourGrid::Build(tile, radius, threads, {}, job.cancel, &c.bounds);
                    if (!grid) return Fail("out of core: density grid: " + grid.error());
                    // The loaded slab's edges; none where it reaches the cloud's end.
                    const double lowEdge = h0 > 0 ? slabGrid.Edge(h0) : -std::numeric_limits<double>::infinity();
                    const double highEdge = h1 < cells ? slabGrid.Edge(h1) : std::numeric_limits<double>::infinity();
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
                    in.SampleMemory();
                    if (shortfall > 0 && (h0 > 0 || h1 < cells)) {
                        // A sparse cell's 16 nearest reach past the slab: load a wider halo.
                        halo = shortfall < 1e299 ? halo + std::int64_t(std::ceil(shortfall / radius)) + 1 : cells;
                        continue;
                    }
                    for (std::size_t i = 0; i < tile.Size(); ++i)
                        if (tileArea[i] != 0.f) area[std::size_t(ids[i])] = tileArea[i];
                    tally.Add(spbr::TallyPointSizes(tile, tileArea, {}, groupTarget, sizing, threads));
                    settled = true;
                    if (halo <= plannedHalo) continue;
                    neededHalo = std::max(neededHalo, halo);
                    // The tiles left were planned as wide as fit with a narrower halo, so
                    // each would need its second pass too: plan them again with this one
                    // (in one process; ranks keep the plan they share). Where even that
                    // does not fit, they start narrow and grow as before.
                    if (split) continue;
                    if (auto rest = slabGrid.Plan(samples->histogram, c.bounds, neededHalo, maxTilePoints, c1)) {
                        slabs->resize(t + 1);
                        slabs->insert(slabs->end(), rest->begin(), rest->end());
                        plannedHalo = neededHalo;
                    }
                }
            }
            return {};
        };
        LUCENT_TRY(agreed(estimateTiles()));
        if (split) {  // each point's area came from one rank's tile, zero elsewhere
            ranks->MaxAll(area);
            ranks->SumAll(tally.area);
            std::uint64_t counts[2] = {std::uint64_t(tiles), std::uint64_t(tilePasses)};
            ranks->SumAll(counts);
            tiles = int(counts[0]), tilePasses = int(counts[1]);
        }
        job.Note(fmt::format("out of core: density in {} tiles ({} passes){}, radius {:.4g}", tiles, tilePasses,
                             split ? fmt::format(" shared by {} ranks", ranks->Count()) : std::string(), radius));
    }

    in.DropPositions();

    // Point size and s as PrepareRender chooses them.
    report.pointSizePx = r.pointSizePx.value_or(1.0);
    if (r.crossSection) {
        report.pointSizePx = spbr::PointSizeOfCrossSection(sizing, *r.crossSection);
    } else if (!r.pointSizePx && target) {
        const spbr::PointSizeChoice choice = spbr::ChoosePointSize(tally, 0.01);
        report.pointSizePx = choice.pointSizePx;
        job.Note(fmt::format("point size {} px (auto; --point-size to override)", report.pointSizePx));
    }
    spbr::FrameSettings frame = MakeFrameSettings(
        r, report.camera, r.crossSection.value_or(spbr::DefaultCrossSection(sizing, report.pointSizePx)));
    frame.backgroundImage = result.photo;
    report.crossSection = frame.crossSection;

    // Multiplicities by global id (the area is then let go).
    std::vector<std::uint16_t> multiplicity;
    if (target) {
        spbr::OpacityOptions o;
        o.crossSection = frame.crossSection, o.repeat = r.repeat, o.seed = r.seed, o.opacity = *target;
        o.ids = globalIds;
        auto m = spbr::MultiplicitiesForOpacity(area, o);
        if (!m) return Fail(m.error());
        report.meanMultiplicity = m->mean;
        multiplicity.assign(m->perPoint.begin(), m->perPoint.end());
        std::vector<float>().swap(area);
    } else {
        multiplicity.assign(std::size_t(c.points), 1);
    }
    if (split) {
        // The ranks send each other draws by these multiplicities: they must have prepared
        // alike (the same options and file), or the exchange would mean nothing.
        std::uint64_t h = Mix64(c.points ^ Mix64(std::uint64_t(r.repeat) ^ Mix64(r.seed)));
        for (const double v : {report.meanMultiplicity, frame.crossSection, report.pointSizePx, report.camera.eye.x(),
                               report.camera.eye.y(), report.camera.eye.z(), report.camera.lookAt.x()})
            h = Mix64(h ^ std::bit_cast<std::uint64_t>(v));
        const std::vector<std::uint64_t> each = GatherAllOf<std::uint64_t>(*ranks, std::span(&h, 1));
        if (std::adjacent_find(each.begin(), each.end(), std::not_equal_to<>()) != each.end())
            return Fail("the ranks prepared different scenes (do the inputs or options differ between ranks?)");
    }
    if (share.begin >= share.end) return nothingToDraw();
    // From here on every rank works alone but for the draws' exchange (DrawExchange).

    // Groups of subsets whose points fit: the widest power-of-two split that does.
    const auto drawnIn = [&](std::uint64_t id, int b, int e) {
        const int m = multiplicity[std::size_t(id)];
        if (m == 0) return false;
        if (m >= r.repeat) return true;
        const int f = int(spbr::FirstSubsetOf(r.seed, keyOf(id), r.repeat));
        // [f, f + m) mod L_R meets [b, e)
        const int end = f + m;
        const bool direct = f < e && end > b;
        const bool wrapped = end > r.repeat && end - r.repeat > b;
        return direct || wrapped;
    };
    // The points of each of `groups` groups in one pass over the multiplicities: a
    // point's subsets f .. f + m - 1 (mod L_R) meet a run of groups, added to a
    // difference array (a run that wraps onto itself meets every group, once).
    const auto subsetsOf = [&](int g, int groups) {
        const int width = share.end - share.begin;
        return std::pair{share.begin + width * g / groups, share.begin + width * (g + 1) / groups};
    };
    // A share of the subsets (a rank's): each point tested against each group.
    const auto pointsPerGroupOfShare = [&](int groups) {
        std::vector<std::uint64_t> count(static_cast<std::size_t>(groups), 0);
        for (int g = 0; g < groups; ++g) {
            const auto [b, e] = subsetsOf(g, groups);
            std::uint64_t points = 0;
#pragma omp parallel for schedule(static) reduction(+ : points)
            for (std::uint64_t id = 0; id < c.points; ++id) points += drawnIn(id, b, e);
            count[std::size_t(g)] = points;
        }
        return count;
    };
    const auto pointsPerGroup = [&](int groups) {
        if (!wholeRender) return pointsPerGroupOfShare(groups);
        std::vector<int> groupOf(std::size_t(r.repeat));
        for (int g = 0; g < groups; ++g)
            for (int j = r.repeat * g / groups; j < r.repeat * (g + 1) / groups; ++j) groupOf[std::size_t(j)] = g;
        std::vector<std::int64_t> diff(std::size_t(groups) + 1, 0);
        std::int64_t everyGroup = 0;
#pragma omp parallel
        {
            std::vector<std::int64_t> mine(diff.size(), 0);
            std::int64_t all = 0;
#pragma omp for schedule(static) nowait
            for (std::uint64_t id = 0; id < c.points; ++id) {
                const int m = multiplicity[std::size_t(id)];
                if (m == 0) continue;
                if (m >= r.repeat) { ++all; continue; }
                const int f = int(spbr::FirstSubsetOf(r.seed, keyOf(id), r.repeat)), last = f + m - 1;
                const int g0 = groupOf[std::size_t(f)];
                if (last < r.repeat) {
                    ++mine[std::size_t(g0)], --mine[std::size_t(groupOf[std::size_t(last)]) + 1];
                    continue;
                }
                const int g1 = groupOf[std::size_t(last - r.repeat)];
                if (g1 >= g0) { ++all; continue; }
                ++mine[std::size_t(g0)], --mine[std::size_t(groups)], ++mine[0], --mine[std::size_t(g1) + 1];
            }
#pragma omp critical
            {
                for (std::size_t g = 0; g < diff.size(); ++g) diff[g] += mine[g];
                everyGroup += all;
            }
        }
        std::vector<std::uint64_t> count(static_cast<std::size_t>(groups), 0);
        std::int64_t running = 0;
        for (std::size_t g = 0; g < count.size(); ++g) running += diff[g], count[g] = std::uint64_t(running + everyGroup);
        return count;
    };
    // The area is gone by now: the groups have its 4 bytes per point too. While a group
    // is drawn, the renderer holds its own sums and hands a copy to the total's.
    const std::uint64_t groupReserved =
        2 * c.points + idBytes + (3 * SumBytesPerPixel(r) + PhotoBytesPerPixel(r)) * pixels + BandBytes(r) + kOutOfCoreFixedBytes;
    const std::uint64_t groupWorking = plan.budget > groupReserved ? plan.budget - groupReserved : 0;
    // A group holds its buffer and what the renderer draws it with: the binned records of
    // one batch of draws, at most one record per stored point of the group (a few more
    // across tile edges), or at natural density the layer rasterizer's frame per thread.
    const int drawThreads = threads > 0 ? threads : omp_get_max_threads();
    const double layerFrames = double(drawThreads) * double(render_cpu::LayerRasterizer::FrameBytes(std::size_t(pixels), !r.bgImage.empty()));
    double largestGroupBytes = 0;  // of the last grouping tried: what the error below asks for
    const auto groupFits = [&](double bufferBytes, double points) {
        const double batch = std::min(points, double(render_cpu::TiledRasterizer::kDefaultBatchDraws));
        const double bytes = bufferBytes + std::max(batch * kBinnedDrawBytes, layerFrames);
        largestGroupBytes = std::max(largestGroupBytes, bytes);
        return bytes <= double(groupWorking);
    };
    // The fewest groups (a power of two, up to the share's subsets) whose every group fits.
    const int shareSubsets = share.end - share.begin;
    const auto fewestGroups = [&](auto&& fits) -> Result<int> {
        for (int groups = 1;; groups = std::min(2 * groups, shareSubsets)) {
            largestGroupBytes = 0;
            if (fits(groups)) return groups;
            if (groups >= shareSubsets)
                return Fail(fmt::format("out of core: one subset holds more points than --memory {} allows; give more "
                                        "memory (at least {})",
                                        FormatBytes(plan.budget),
                                        FormatBytes(groupReserved + std::uint64_t(std::ceil(largestGroupBytes)))));
        }
    };
    std::vector<std::uint64_t> groupPoints;
    auto gatherGroups = fewestGroups([&](int groups) {
        groupPoints = pointsPerGroup(groups);
        const double most = double(*std::max_element(groupPoints.begin(), groupPoints.end()));
        return groupFits(most * kGroupPointBytes, most);
    });
    int groups = gatherGroups ? *gatherGroups : shareSubsets;

    // Several groups: the drawn points go once to a temporary file of splats, which
    // each group reads (SplatSpill), where the disk has room; else every group reads
    // the input again.
    std::optional<SplatSpill> spill;
    // On ranks whose every share fits in memory, each reads only its own records and sends
    // the draws to the ranks that draw them (DrawExchange); the decision is collective.
    const bool exchangeable = split && ranks->Count() <= r.repeat && !plan.tempFolder.empty();
    if ((groups > 1 || !wholeRender) && !plan.tempFolder.empty()) {
        const auto setUpSpill = [&]() -> Result<void> {
            spill.emplace(multiplicity, r.repeat, r.seed, threads, share, globalIds);
            const int sortThreads = threads > 0 ? threads : omp_get_max_threads();
            auto spillGroups = fewestGroups([&](int n) {
                for (int g = 0; g < n; ++g) {
                    const auto [b, e] = subsetsOf(g, n);
                    const double bytes = double(spill->PointsIn(b, e)) * sizeof(spbr::Splat) +
                                         double(spill->LargestBucketIn(b, e)) * kSortScratchPointBytes * sortThreads;
                    if (!groupFits(bytes, double(spill->PointsIn(b, e)))) return false;
                }
                return true;
            });
            const std::filesystem::path spillPath = plan.tempFolder / "spill";
            Result<void> room;
            if (!spillGroups) {
                spill.reset();
                if (!gatherGroups) return Fail(spillGroups.error());
            } else if (*spillGroups == 1) {
                spill->OpenInMemory();  // they fit: no file
            } else if (room = io::CheckFreeSpace(spillPath, spill->Bytes() + kSpillDiskMargin); !room) {
                job.Note(fmt::format("out of core: no room for the temporary file ({}); each group reads the input again",
                                     room.error()));
                spill.reset();
            } else {
                auto file = io::TemporaryFile::Create(plan.tempFolder);
                if (!file) return Fail(file.error());
                LUCENT_TRY(spill->Open(std::move(*file), std::min<std::uint64_t>(kSpillBufferBytes, groupWorking / 2)));
            }
            if (spill) groups = *spillGroups;
            return {};
        };
        const Result<void> set = setUpSpill();
        LUCENT_TRY(exchangeable ? agreed(set) : set);
        std::uint64_t inMemory[2] = {spill && spill->InMemory() ? 1u : 0u, 1};
        if (exchangeable) ranks->SumAll(inMemory);
        const bool exchange = exchangeable && inMemory[0] == inMemory[1];
        if (spill) {
            const auto spillStart = std::chrono::steady_clock::now();
            if (exchange) {
                LUCENT_TRY(ExchangeDraws(in, *spill, multiplicity, r.repeat, r.seed, ownColours, *ranks,
                                         threads));
            } else {
                LUCENT_TRY(in.Run("out of core: keeping the drawn points", [&](const PointCloud& block, std::uint64_t firstId) {
                    return spill->Add(block, firstId, multiplicity, ownColours, threads);
                }));
                LUCENT_TRY(spill->Finish());
            }
            job.Note(fmt::format("out of core: {} drawn points ({}) kept {}{} in {:.1f} s", spill->Points(),
                                 FormatBytes(spill->Bytes()),
                                 groups == 1 ? "in memory" : "in a temporary file in " + plan.tempFolder.string(),
                                 exchange ? ", sent by the ranks that read them" : "", SecondsSince(spillStart)));
        }
    }

    if (!spill && !gatherGroups) return Fail(gatherGroups.error());

    const double secondsBefore = SecondsSince(start);
    double secondsGather = 0, secondsBuild = 0, secondsRender = 0;
    // Group g's splat buffer, from the spill or from the input.
    const auto loadGroup = [&](int g) -> Result<spbr::SplatBuffer> {
        const auto [b, e] = subsetsOf(g, groups);
        const auto gatherStart = std::chrono::steady_clock::now();
        if (spill) {
            auto loaded = spill->Load(b, e, c.bounds, c.origin, c.hasNormals, threads);
            secondsBuild += SecondsSince(gatherStart);
            return loaded;
        }
        PointCloud points;
        points.origin = c.origin;
        std::vector<std::uint64_t> ids;
        std::vector<std::uint16_t> m;
        const bool normals = c.hasNormals;
        const bool colour = ownColours;
        // Sized exactly: growing would copy, and hold twice the group for a moment.
        const std::size_t expected = std::size_t(groupPoints[std::size_t(g)]);
        points.x.reserve(expected), points.y.reserve(expected), points.z.reserve(expected), points.rgba.reserve(expected);
        if (normals) points.nx.reserve(expected), points.ny.reserve(expected), points.nz.reserve(expected);
        ids.reserve(expected), m.reserve(expected);
        LUCENT_TRY(in.Run(fmt::format("out of core: subsets {}-{}", b, e - 1),
                          [&](const PointCloud& block, std::uint64_t firstId) -> Result<void> {
                              for (std::size_t i = 0; i < block.Size(); ++i) {
                                  const std::uint64_t id = firstId + i;
                                  if (!drawnIn(id, b, e)) continue;
                                  points.x.push_back(block.x[i]), points.y.push_back(block.y[i]), points.z.push_back(block.z[i]);
                                  points.rgba.push_back(colour ? block.rgba[i] : PackRgb(200, 200, 200));
                                  if (normals) points.nx.push_back(block.nx[i]), points.ny.push_back(block.ny[i]), points.nz.push_back(block.nz[i]);
                                  ids.push_back(keyOf(id));
                                  m.push_back(multiplicity[std::size_t(id)]);
                              }
                              return {};
                          }));
        spbr::SplatBufferPart part;
        part.ids = ids;
        part.mortonBounds = c.bounds;
        part.subsetBegin = b, part.subsetEnd = e;
        const auto buildStart = std::chrono::steady_clock::now();
        secondsGather += std::chrono::duration<double>(buildStart - gatherStart).count();
        spbr::SplatBuffer buffer = spbr::BuildSplatBuffer(points, m, r.repeat, r.seed, {}, part, job.cancel);
        secondsBuild += SecondsSince(buildStart);
        return buffer;
    };
    // The sums of every group for one frame: the whole image, or a tile of a print. One
    // group's buffer is kept for every frame (loading it from memory moves it); more
    // groups are loaded again for each. The report counts the first frame's buffers.
    std::optional<spbr::SplatBuffer> onlyGroup;
    bool counted = false;
    const auto renderFrame = [&](const spbr::FrameSettings& f, const ProgressFn& progress) -> Result<spbr::SubsetSums> {
        spbr::SubsetSums total(f.Width(), f.Height(), r.repeat, f.backgroundImage != nullptr);
        for (int g = 0; g < groups; ++g) {
            const auto [b, e] = subsetsOf(g, groups);
            std::optional<spbr::SplatBuffer> loaded;
            if (groups > 1 || !onlyGroup) {
                auto next = loadGroup(g);
                if (!next) return Fail(next.error());
                (groups == 1 ? onlyGroup : loaded) = std::move(*next);
            }
            const spbr::SplatBuffer& buffer = groups == 1 ? *onlyGroup : *loaded;
            if (IsCancelled(job.cancel)) return Fail("cancelled");
            const auto renderStart = std::chrono::steady_clock::now();
            render_cpu::StochasticRenderer renderer(buffer);
            renderer.Begin(f);
            renderer.RenderSubsets(b, e - b, progress, job.cancel);
            in.SampleMemory();
            secondsRender += SecondsSince(renderStart);
            if (IsCancelled(job.cancel)) return Fail("cancelled");
            LUCENT_TRY(total.Add(renderer.Sums()));
            if (counted) continue;
            report.storedSplats += buffer.splats.size();
            report.draws += buffer.DrawCount();
            report.bufferBytes = std::max(report.bufferBytes, buffer.MemoryBytes());
        }
        counted = true;
        return total;
    };
    report.renderer = "cpu";
    if (print) {
        print->report.render = report;
        if (print->beforeRendering) LUCENT_TRY(print->beforeRendering(report));
        const auto printStart = std::chrono::steady_clock::now();
        const TileDrawer draw = [&](const spbr::FrameSettings& tileFrame, const ProgressFn& progress, ImageRGB& image) {
            auto sums = renderFrame(tileFrame, progress);
            if (!sums) return Result<void>(Fail(sums.error()));
            image = spbr::Resolve(*sums, r.background, threads, tileFrame.backgroundImage.get());
            return Result<void>();
        };
        LUCENT_TRY(WriteTiledPrint(r, print->png, frame, photoSource, draw, job, print->report));
        print->report.render.storedSplats = report.storedSplats, print->report.render.draws = report.draws;
        print->report.render.bufferBytes = report.bufferBytes;
        print->report.render.secondsRender = SecondsSince(printStart);
    } else {
        auto total = renderFrame(frame, job.progress);
        if (!total) return Fail(total.error());
        result.sums = std::move(*total);
    }
    job.Note(fmt::format("out of core: {:.1f} s before the groups, then per group reading {:.1f} s, splat buffers "
                         "{:.1f} s, drawing {:.1f} s in all",
                         secondsBefore, secondsGather, secondsBuild, secondsRender));
    job.Note(fmt::format("out of core: {} group{} of subsets; {} passes over the file ({:.1f} s); peak anonymous memory {} "
                         "(resident {}, file pages included)",
                         groups, groups == 1 ? "" : "s", in.Count(), in.Seconds(), FormatBytes(in.PeakAnonymous()), FormatBytes(PeakResidentBytes())));
    report.secondsPrepare = SecondsSince(start);
    if (print) print->report.render.secondsPrepare = secondsBefore;
    return result;
}

}  // namespace

Result<ShareResult> RenderOutOfCoreShare(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                         const MemoryPlan& plan, SubsetShare share, const JobControl& job,
                                         const RankGroup* ranks) {
    return RenderOutOfCoreParts(inputs, request, plan, share, job, ranks, nullptr);
}

namespace {

// The print of inputs that have the normals it needs.
Result<TiledPrintReport> PrintInTiles(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                      const MemoryPlan& plan, const std::filesystem::path& png, const JobControl& job,
                                      const std::function<Result<void>(const RenderReport&)>& beforeRendering) {
    PrintTo print{png, beforeRendering, {}};
    auto parts = RenderOutOfCoreParts(inputs, request, plan, {0, request.repeat}, job, nullptr, &print);
    if (!parts) return Fail(parts.error());
    return std::move(print.report);
}

}  // namespace

Result<TiledPrintReport> RenderOutOfCoreTiledPrint(std::span<const std::filesystem::path> inputs, const RenderRequest& request,
                                                   const MemoryPlan& plan, const std::filesystem::path& png,
                                                   const JobControl& job,
                                                   const std::function<Result<void>(const RenderReport&)>& beforeRendering) {
    if (!request.tileSize) return Fail("tile_size: a tiled print needs a tile size");
    const Result<bool> normalsFirst = NeedsNormalsFirst(inputs, request);  // as RenderOutOfCore does
    if (!normalsFirst) return Fail(normalsFirst.error());
    if (*normalsFirst)
        return WithNormalsFirstReturning(inputs[0], request, plan, job, [&](const std::filesystem::path& withNormals) {
            return PrintInTiles({&withNormals, 1}, request, plan, png, job, beforeRendering);
        });
    return PrintInTiles(inputs, request, plan, png, job, beforeRendering);
}

}  // namespace lucent::pipelines
