#include "lucent/spbr/OpacityControl.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/core/Check.h"
#include "lucent/core/Random.h"
#include "lucent/index/NeighbourGrid.h"
#include "lucent/index/NormalEstimation.h"

namespace lucent::spbr {

constexpr std::size_t kRungs = kPointSizeLadderPx.size();

double AreaRadius(double r20, double extent, int neighbours) {
    // The counting radius R holds about `neighbours` points: R20 (the 20-neighbour
    // radius) scaled by sqrt(neighbours / 20), as on a surface the count grows with the
    // square of the radius. Cells of side R, so the 27 cells around a point cover R.
    const int wanted = std::max(neighbours, 1);
    return std::max(r20 > 0 ? r20 * std::sqrt(double(wanted) / 20.0) : extent / 1000, extent * 1e-6);
}

CellAreaEstimate EstimateCellArea(const index::NeighbourGrid& grid, const PointCloud& cloud, std::size_t cell,
                                  double radius, std::vector<index::Neighbour>& found) {
    // One estimate per grid cell, from the cell's first point, shared by the cell's
    // points: density varies over metres, a cell spans centimetres. With N the points
    // within R of it (itself included, so N >= 1), a = pi R^2 / N: the others are about
    // Poisson with mean lambda = density pi R^2, and E[1 / (1 + Poisson(lambda))] =
    // (1 - e^-lambda) / lambda, unbiased for 1 / density up to e^-lambda. Where N is
    // small (a scan's far, sparse parts) that bias and the noise grow, so there a =
    // pi r_16^2 / 16 from the 16 nearest others, unbiased at any density but slower.
    constexpr std::uint32_t kMinCount = 16;
    constexpr int kFallbackNeighbours = 16;
    const std::uint32_t begin = grid.CellBegin(cell);
    const std::uint32_t within = grid.CountWithin(cell, begin, radius);
    CellAreaEstimate e;
    if (within >= kMinCount) {
        e.area = float(std::numbers::pi * radius * radius / double(within));
        return e;
    }
    // k + 1: the point itself comes back first (distance 0)
    grid.KnnQuery(cloud.Local(grid.OriginalIndex(begin)), kFallbackNeighbours + 1, found);
    const float rk2 = found.empty() ? 0.f : found.back().distanceSquared;
    e.area = float(std::numbers::pi) * rk2 / float(std::max<std::size_t>(found.size(), 2) - 1);
    e.nearest = found.size() == std::size_t(kFallbackNeighbours) + 1 ? std::sqrt(double(rk2)) : std::numeric_limits<double>::infinity();
    return e;
}

bool EstimateCellAreas(const index::NeighbourGrid& grid, const PointCloud& cloud, double radius,
                       std::span<float> cellArea, int threads, const ProgressFn& progress, const CancelToken* cancel) {
    const int threadCount = threads > 0 ? threads : omp_get_max_threads();
    const std::size_t cells = grid.CellCount();
    LUCENT_CHECK(cellArea.size() == cells);
    std::atomic<std::size_t> done{0};
    constexpr std::size_t kChunkCells = 1024;  // the schedule's chunk: a chunk starts at a multiple
    bool skipped = false;
#pragma omp parallel num_threads(threadCount) reduction(|| : skipped)
    {
        std::vector<index::Neighbour> found;
#pragma omp for schedule(dynamic, kChunkCells)
        for (std::size_t c = 0; c < cells; ++c) {
            if (!skipped && c % kChunkCells == 0) skipped = IsCancelled(cancel);
            if (skipped) continue;
            cellArea[c] = EstimateCellArea(grid, cloud, c, radius, found).area;
            if ((c & 0xFFF) == 0) {
                done += 0x1000;
                if (progress && omp_get_thread_num() == 0)
                    progress("estimating point density", 0.2 + 0.7 * double(done.load()) / double(cells));
            }
        }
    }
    return !skipped;
}

namespace {

// area[i] = cellArea[cell of point i] for every indexed point. Writing in the grid's
// (cell) order would store to a random place per point, a cache miss each (90% of the
// count stage's own time at 100M points); instead the (point, value) pairs are first
// binned by blocks of 64k consecutive points (one write stream per block), then each
// block is written where its 256 KB of values stay in cache.
void WriteCellValuesToPoints(const index::NeighbourGrid& grid, std::span<const float> cellArea, std::span<float> area,
                             int threads) {
    constexpr int kBlockBits = 16;
    const std::size_t cells = grid.CellCount(), blocks = (area.size() >> kBlockBits) + 1;
    const std::span<const std::uint32_t> original = grid.SortedToOriginal();
    // Thread t bins the cells [c0, c1) of cellsOf(t): counts first, then places.
    const auto cellsOf = [&](int t) {
        return std::pair{cells * std::size_t(t) / std::size_t(threads), cells * std::size_t(t + 1) / std::size_t(threads)};
    };
    std::vector<std::vector<std::size_t>> at(std::size_t(threads), std::vector<std::size_t>(blocks, 0));
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
        auto& count = at[std::size_t(t)];
        const auto [c0, c1] = cellsOf(t);
        for (std::size_t s = grid.CellBegin(c0); s < grid.CellBegin(c1); ++s) ++count[original[s] >> kBlockBits];
    }
    std::vector<std::size_t> blockStart(blocks + 1, 0);
    for (std::size_t b = 0, next = 0; b < blocks; ++b) {
        blockStart[b] = next;
        for (auto& count : at) {
            const std::size_t k = count[b];
            count[b] = next;
            next += k;
        }
        blockStart[b + 1] = next;
    }
    LargeVector<std::uint64_t> binned(original.size());  // point << 32 | the value's bits
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
        auto& place = at[std::size_t(t)];
        const auto [c0, c1] = cellsOf(t);
        for (std::size_t c = c0; c < c1; ++c) {
            const std::uint64_t value = std::bit_cast<std::uint32_t>(cellArea[c]);
            for (std::uint32_t s = grid.CellBegin(c); s < grid.CellBegin(c + 1); ++s)
                binned[place[original[s] >> kBlockBits]++] = std::uint64_t(original[s]) << 32 | value;
        }
    }
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads)
    for (std::size_t b = 0; b < blocks; ++b)
        for (std::size_t k = blockStart[b]; k < blockStart[b + 1]; ++k)
            area[binned[k] >> 32] = std::bit_cast<float>(std::uint32_t(binned[k]));
}

}  // namespace

LargeVector<float> EstimateAreaPerPoint(const PointCloud& cloud, int neighbours, int threads,
                                        const ProgressFn& progress, const CancelToken* cancel) {
    const std::size_t n = cloud.Size();
    LargeVector<float> area(n, 0.f);
    if (n < 2 || IsCancelled(cancel)) return area;
    const int threadCount = threads > 0 ? threads : omp_get_max_threads();
    ReportProgress(progress, "estimating point density", 0.0);
    const double r20 = index::DefaultRadius(cloud, index::kDefaultNormalSeed, threadCount, cancel);
    const double radius = AreaRadius(r20, double(ComputeBounds(cloud).Extent().maxCoeff()), neighbours);
    if (IsCancelled(cancel)) return area;
    auto grid = index::NeighbourGrid::Build(cloud, radius, threadCount, {}, cancel);
    if (!grid) return area;  // nothing indexable: callers then draw every point once
    if (IsCancelled(cancel)) return area;
    ReportProgress(progress, "estimating point density", 0.2);
    LargeVector<float> cellArea(grid->CellCount());
    const bool skipped = !EstimateCellAreas(*grid, cloud, radius, cellArea, threadCount, progress, cancel);
    if (skipped) return area;
    WriteCellValuesToPoints(*grid, cellArea, area, threadCount);
    ReportProgress(progress, "estimating point density", 1.0);
    return area;
}

namespace {

// Opacity A needs m = -L_R ln(1 - A) a / s; this is m / a.
double MultiplicityPerArea(double opacity, const OpacityOptions& o) {
    return -double(o.repeat) * std::log(1.0 - opacity) / o.crossSection;
}

Result<void> CheckOpacity(double opacity, const OpacityOptions& o) {
    if (!(opacity > 0.0 && opacity < 1.0)) return Fail(fmt::format("opacity: must lie in (0, 1), got {}", opacity));
    if (!(o.crossSection > 0.0)) return Fail("point cross-section must be positive");
    return {};
}

// m rounded at random to floor(m) or ceil(m), by a draw keyed on the global id so that
// its expectation is exact, and capped at L_R.
std::uint16_t RoundedMultiplicity(double m, std::uint64_t globalId, const OpacityOptions& o, std::size_t& capped) {
    // A point with no measurable neighbourhood (duplicates): draw it once.
    if (!(m > 0.0) || !std::isfinite(m)) m = 1.0;
    if (m > double(o.repeat)) {
        m = double(o.repeat);
        ++capped;
    }
    const double lo = std::floor(m);
    const bool up = double(UnitFloat(HashIndex(o.seed, globalId, 7))) < m - lo;
    return std::uint16_t(lo + (up ? 1.0 : 0.0));
}

}  // namespace

Result<Multiplicities> MultiplicitiesForOpacity(std::span<const float> areaPerPoint, const OpacityOptions& o) {
    LUCENT_TRY(CheckOpacity(o.opacity, o));
    LUCENT_CHECK(o.ids.empty() || o.ids.size() == areaPerPoint.size());
    Multiplicities result;
    result.perPoint.resize(areaPerPoint.size());
    const double factor = MultiplicityPerArea(o.opacity, o);
    double sum = 0;
    std::size_t capped = 0;
#pragma omp parallel for schedule(static) reduction(+ : sum, capped)
    for (std::size_t i = 0; i < areaPerPoint.size(); ++i) {
        const double m = factor * double(areaPerPoint[i]);
        sum += std::isfinite(m) && m > 0.0 ? m : 1.0;
        result.perPoint[i] = RoundedMultiplicity(m, o.ids.empty() ? o.firstId + i : o.ids[i], o, capped);
    }
    result.capped = capped;
    result.mean = areaPerPoint.empty() ? 0.0 : sum / double(areaPerPoint.size());
    return result;
}

PointSizeChoice ChoosePointSize(const PointCloud& cloud, std::span<const float> areaPerPoint,
                                const camera::Camera& camera, double opacity, double maxShortFraction, int threads) {
    const std::optional<double> target[1] = {opacity};
    return ChoosePointSize(cloud, areaPerPoint, {}, target, camera, maxShortFraction, threads);
}

PointSizeTally TallyPointSizes(const PointCloud& cloud, std::span<const float> areaPerPoint,
                               std::span<const std::uint16_t> groupOfPoint,
                               std::span<const std::optional<double>> groupOpacity, const camera::Camera& camera,
                               int threads) {
    PointSizeTally tally;
    const std::size_t n = std::min(cloud.Size(), areaPerPoint.size());
    LUCENT_CHECK(groupOfPoint.empty() ? !groupOpacity.empty() : groupOfPoint.size() >= n);
    // q = a -ln(1 - A) / f^2, f the pixel footprint at the look-at distance: a point is
    // short at side p (pixels) when q > p^2. Per group; NaN where a group has no target.
    const double footprint = camera.PixelFootprintAt(camera.LookAtDistance());
    std::vector<double> toQOfGroup(groupOpacity.size(), std::numeric_limits<double>::quiet_NaN());
    bool anyTarget = false;
    for (std::size_t g = 0; g < groupOpacity.size(); ++g) {
        const std::optional<double>& opacity = groupOpacity[g];
        if (!opacity || !(*opacity > 0 && *opacity < 1)) continue;
        toQOfGroup[g] = -std::log(1.0 - *opacity) / (footprint * footprint);
        anyTarget = true;
    }
    if (n == 0 || !anyTarget || !(footprint > 0)) return tally;
    // A point claims at most the area the ladder's largest side can close (q = 64 at
    // 8 px): beyond that its neighbourhood is empty space (a stray point, the fringe of
    // a scan) that no choice here changes, and 34 stray points of the lion scan would
    // otherwise claim 8% of its area. So a weight is at most 2^18 units and no sum of
    // fewer than 2^46 points overflows.
    constexpr double kUnitsPerQ = 4096;
    const double maxQ = kPointSizeLadderPx.back() * kPointSizeLadderPx.back();
    std::array<double, kRungs> sideSquared;
    for (std::size_t k = 0; k < kRungs; ++k) sideSquared[k] = kPointSizeLadderPx[k] * kPointSizeLadderPx[k];

    const camera::PixelProjection pr = camera::MakePixelProjection(camera, cloud.origin);
    const float width = float(camera.width), height = float(camera.height);
    // area[b]: the area of the visible points short at the first b rungs exactly.
    std::uint64_t area[kRungs + 1] = {};
    const int threadCount = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for num_threads(threadCount) schedule(static) reduction(+ : area[:kRungs + 1])
    for (std::size_t i = 0; i < n; ++i) {
        float px = 0, py = 0;
        if (!pr.Project(cloud.Local(i), px, py) || !(px >= 0 && px < width && py >= 0 && py < height)) continue;
        const double toQ = toQOfGroup[groupOfPoint.empty() ? 0 : groupOfPoint[i]];
        if (!(toQ > 0)) continue;  // hidden, or at its natural density
        const double q = double(areaPerPoint[i]) * toQ;
        if (!(q > 0) || !std::isfinite(q)) continue;  // no measurable area (duplicates)
        std::size_t rungsShort = 0;
        while (rungsShort < kRungs && q > sideSquared[rungsShort]) ++rungsShort;
        area[rungsShort] += std::uint64_t(std::round(std::min(q, maxQ) * kUnitsPerQ));
    }
    std::copy(std::begin(area), std::end(area), tally.area.begin());
    return tally;
}

void PointSizeTally::Add(const PointSizeTally& other) {
    for (std::size_t k = 0; k < area.size(); ++k) area[k] += other.area[k];
}

PointSizeChoice ChoosePointSize(const PointSizeTally& tally, double maxShortFraction) {
    PointSizeChoice choice;
    std::uint64_t total = 0;
    for (std::uint64_t a : tally.area) total += a;
    if (total == 0) return choice;
    std::uint64_t shortArea = total - tally.area[0];  // short at rung 0: every bucket above 0
    bool chosen = false;
    for (std::size_t k = 0; k < kRungs; ++k) {
        choice.shortAreaFraction[k] = double(shortArea) / double(total);
        if (!chosen && choice.shortAreaFraction[k] <= maxShortFraction) choice.pointSizePx = kPointSizeLadderPx[k], chosen = true;
        shortArea -= tally.area[k + 1];
    }
    if (!chosen) choice.pointSizePx = kPointSizeLadderPx.back(), choice.reached = false;
    return choice;
}

PointSizeChoice ChoosePointSize(const PointCloud& cloud, std::span<const float> areaPerPoint,
                                std::span<const std::uint16_t> groupOfPoint,
                                std::span<const std::optional<double>> groupOpacity, const camera::Camera& camera,
                                double maxShortFraction, int threads) {
    return ChoosePointSize(TallyPointSizes(cloud, areaPerPoint, groupOfPoint, groupOpacity, camera, threads),
                           maxShortFraction);
}

Result<Multiplicities> MultiplicitiesForGroups(std::span<const float> areaPerPoint,
                                               std::span<const std::uint16_t> groupOfPoint,
                                               std::span<const std::optional<double>> groupOpacity,
                                               const OpacityOptions& o) {
    // Per group: m / a, 0 for a hidden group, NaN for one at its natural density.
    std::vector<double> factor(groupOpacity.size());
    for (std::size_t g = 0; g < groupOpacity.size(); ++g) {
        const auto& target = groupOpacity[g];
        if (!target) factor[g] = std::numeric_limits<double>::quiet_NaN();
        else if (*target == 0.0) factor[g] = 0.0;
        else {
            LUCENT_TRY(CheckOpacity(*target, o));
            factor[g] = MultiplicityPerArea(*target, o);
        }
    }
    const bool needsArea = std::any_of(factor.begin(), factor.end(), [](double f) { return f > 0.0; });
    LUCENT_CHECK(areaPerPoint.size() == groupOfPoint.size() || !needsArea);
    Multiplicities result;
    result.perPoint.resize(groupOfPoint.size());
    double sum = 0;
    std::size_t capped = 0;
#pragma omp parallel for schedule(static) reduction(+ : sum, capped)
    for (std::size_t i = 0; i < groupOfPoint.size(); ++i) {
        const std::size_t g = groupOfPoint[i];
        LUCENT_DCHECK(g < factor.size());
        if (std::isnan(factor[g])) {
            result.perPoint[i] = 1, sum += 1.0;
        } else if (factor[g] == 0.0) {
            result.perPoint[i] = 0;
        } else {
            const double m = factor[g] * double(areaPerPoint[i]);
            sum += std::isfinite(m) && m > 0.0 ? m : 1.0;
            result.perPoint[i] = RoundedMultiplicity(m, o.ids.empty() ? o.firstId + i : o.ids[i], o, capped);
        }
    }
    result.capped = capped;
    result.mean = groupOfPoint.empty() ? 0.0 : sum / double(groupOfPoint.size());
    return result;
}

double SpbrOpacity(double crossSection, double surfaceArea, double points, int repeat) {
    return 1.0 - std::pow(1.0 - crossSection / surfaceArea, points / double(repeat));
}

}  // namespace lucent::spbr
