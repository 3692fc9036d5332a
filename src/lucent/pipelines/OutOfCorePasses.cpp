#include "lucent/pipelines/OutOfCorePasses.h"

#include <algorithm>
#include <numeric>

#include <fmt/core.h>

#include "lucent/index/KthDistanceNearQueries.h"

namespace lucent::pipelines {
namespace {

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

}  // namespace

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

SlabGrid::SlabGrid(const Bounds& bounds, int axis, double cellSize)
    : axis_(axis), lo_(double(bounds.min[axis])), cellSize_(cellSize), inv_(1.0 / cellSize),
      cells_(std::int64_t(std::floor((double(bounds.max[axis]) - double(bounds.min[axis])) * (1.0 / cellSize))) + 1) {}

Result<std::vector<std::pair<std::int64_t, std::int64_t>>> SlabGrid::Plan(const std::vector<std::uint64_t>& histogram,
                                                                          const Bounds& bounds, std::int64_t halo,
                                                                          std::uint64_t maxPoints) const {
    const auto pointsIn = [&](std::int64_t c0, std::int64_t c1) {  // cells [c0, c1)
        c0 = std::max<std::int64_t>(c0, 0), c1 = std::min(c1, cells_);
        if (c1 <= c0) return std::uint64_t(0);
        std::uint64_t sum = 0;
        const std::size_t last = HistogramBin(float(Edge(c1)), bounds, axis_);
        for (std::size_t b = HistogramBin(float(Edge(c0)), bounds, axis_); b <= last; ++b) sum += histogram[b];
        return sum;
    };
    std::vector<std::pair<std::int64_t, std::int64_t>> slabs;
    for (std::int64_t c0 = 0; c0 < cells_;) {
        std::int64_t c1 = c0 + 1;
        if (pointsIn(c0 - halo, c1 + halo) > maxPoints) return Fail("one slab of the grid holds more points than memory allows");
        for (std::int64_t step = 1; c1 < cells_;) {  // widen by doubling steps while it fits
            const std::int64_t next = std::min(cells_, c1 + step);
            if (pointsIn(c0 - halo, next + halo) <= maxPoints) c1 = next, step *= 2;
            else if (step == 1) break;
            else step = 1;  // restart doubling from the current end
        }
        slabs.emplace_back(c0, c1);
        c0 = c1;
    }
    return slabs;
}

Result<Slab> LoadSlab(InputPasses& in, const SlabGrid& grid, std::int64_t h0, std::int64_t h1, const std::string& stage) {
    Slab slab;
    LUCENT_TRY(in.Run(stage, [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
        if (slab.points.Empty()) slab.points.origin = b.origin;
        const std::vector<float>& along = grid.Axis() == 0 ? b.x : grid.Axis() == 1 ? b.y : b.z;
        for (std::size_t i = 0; i < b.Size(); ++i) {
            const std::int64_t k = grid.CellOf(along[i]);
            if (k < h0 || k >= h1) continue;
            slab.points.x.push_back(b.x[i]), slab.points.y.push_back(b.y[i]), slab.points.z.push_back(b.z[i]);
            slab.ids.push_back(firstId + i);
        }
        return {};
    }));
    return slab;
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

Result<OrientationsOfFile> AnalyseOrientationsOutOfCore(const std::filesystem::path& input,
                                                        const std::optional<Eigen::Vector3d>& givenUp,
                                                        const JobControl& job) {
    InputPasses in(input, job);
    auto summary = Summarise(in);
    if (!summary) return Fail(summary.error());
    if (!summary->hasNormals) return Fail(input.string() + ": out of core needs normals in the file (lucent normals writes them)");
    OrientationsOfFile result;
    result.droppedPoints = in.Dropped();
    auto samples = DrawSamples(in, *summary, true);
    if (!samples) return Fail(samples.error());
    analysis::OrientationOptions options;  // as OrientationsOf: the convention of a file that is no depth image
    options.givenUp = givenUp;
    result.orientations = analysis::AnalyseOrientations(samples->surface, options);
    result.points = summary->points;
    result.passes = in.Count();
    result.peakAnonymousBytes = in.PeakAnonymous();
    return result;
}

}  // namespace lucent::pipelines
