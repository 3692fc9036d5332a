#include "lucent/pipelines/OutOfCorePasses.h"

#include <algorithm>
#include <bit>
#include <numeric>

#include <fmt/core.h>

#include "lucent/core/Check.h"
#include "lucent/index/KthDistanceNearQueries.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/TextReaders.h"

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
        // A pass over one rank's records starts past the ids before them.
        if (!started_) {
            while (next_ < order_.size() && ids_[order_[next_]] < firstId) ++next_;
            first_ = next_, started_ = true;
        }
        while (next_ < order_.size() && ids_[order_[next_]] < firstId + block.Size()) {
            position_[order_[next_]] = block.Local(std::size_t(ids_[order_[next_]] - firstId));
            ++next_;
        }
    }
    const std::vector<Eigen::Vector3f>& Positions() const { return position_; }
    // Collective: every rank's found positions in every rank's list.
    void Combine(const RankGroup& ranks) {
        struct Found {
            std::uint64_t at;
            float p[3];
        };
        std::vector<Found> mine;
        for (std::size_t k = first_; k < next_; ++k)
            mine.push_back({order_[k], {position_[order_[k]].x(), position_[order_[k]].y(), position_[order_[k]].z()}});
        for (const Found& f : GatherAllOf<Found>(ranks, mine)) position_[std::size_t(f.at)] = {f.p[0], f.p[1], f.p[2]};
    }

private:
    std::vector<std::size_t> order_;
    std::vector<std::uint64_t> ids_;
    std::vector<Eigen::Vector3f> position_;
    std::size_t next_ = 0, first_ = 0;
    bool started_ = false;
};

// Collective: every rank's floats, in rank order.
void ConcatenateOnRanks(const RankGroup& ranks, std::vector<float>& values) { values = GatherAllOf<float>(ranks, values); }

void ConcatenateOnRanks(const RankGroup& ranks, std::vector<Eigen::Vector3f>& points) {
    std::vector<float> flat;
    flat.reserve(3 * points.size());
    for (const Eigen::Vector3f& p : points) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
    ConcatenateOnRanks(ranks, flat);
    points.resize(flat.size() / 3);
    for (std::size_t i = 0; i < points.size(); ++i) points[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
}

// Pass 1's visit: the summary, block by block.
class Summariser {
public:
    void Visit(const PointCloud& b) {
        if (first_) s_.origin = b.origin, s_.crs = b.crs, s_.hasNormals = b.HasNormals(), s_.hasColour = b.HasColour(), first_ = false;
        const Bounds bb = ComputeBounds(b);
        if (!bb.Empty()) s_.bounds.Extend(bb.min), s_.bounds.Extend(bb.max);
        s_.colour.Merge(MeasureColour(b));
        s_.points += b.Size();
    }
    const CloudSummary& Summary() const { return s_; }
    // Collective: the summary of every rank's points, in rank order (the origin, CRS and
    // columns are the file's, alike on every rank that saw a block).
    void Combine(const RankGroup& ranks) {
        struct Part {
            std::uint64_t points;
            float min[3], max[3];
            ColourStats colour;
        };
        Part mine{s_.points, {}, {}, s_.colour};
        for (int a = 0; a < 3; ++a) mine.min[a] = s_.bounds.min[a], mine.max[a] = s_.bounds.max[a];
        CloudSummary all = s_;
        all.points = 0, all.bounds = Bounds(), all.colour = ColourStats();
        for (const Part& p : GatherAllOf<Part>(ranks, std::span(&mine, 1))) {
            all.points += p.points;
            const Bounds b{{p.min[0], p.min[1], p.min[2]}, {p.max[0], p.max[1], p.max[2]}};
            if (!b.Empty()) all.bounds.Extend(b.min), all.bounds.Extend(b.max);
            all.colour.Merge(p.colour);
        }
        s_ = std::move(all);
    }

private:
    CloudSummary s_;
    bool first_ = true;
};

// Pass 2's visit: the samples by global id of a cloud of n finite points (the histogram
// too when the bounds are known).
class Sampler {
public:
    Sampler(std::uint64_t n, const Eigen::Vector3d& origin, bool wantSurface, const Bounds* bounds)
        : n_(n), framingIds_(n < kFramingSampleMinimum ? std::vector<std::uint64_t>() : FramingSampleIds(n)),
          radiusIds_(index::DefaultRadiusSampleIds(n, index::kDefaultNormalSeed)), framing_(framingIds_),
          radius_(radiusIds_), wantSurface_(wantSurface), bounds_(bounds), colourStep_(ColourSampleStep(std::size_t(n))) {
        s_.radiusIds = radiusIds_;
        s_.surface.origin = origin;
        if (bounds_) s_.histogram.assign(kHistogramBins, 0), axis_ = LongestAxis(*bounds_);
    }
    void Visit(const PointCloud& b, std::uint64_t firstId) {
        framing_.Visit(b, firstId);
        radius_.Visit(b, firstId);
        const PointCloud sub = index::NeighbourDistanceSubsample(b, std::size_t(n_), firstId);
        s_.guessSubsample.x.insert(s_.guessSubsample.x.end(), sub.x.begin(), sub.x.end());
        s_.guessSubsample.y.insert(s_.guessSubsample.y.end(), sub.y.begin(), sub.y.end());
        s_.guessSubsample.z.insert(s_.guessSubsample.z.end(), sub.z.begin(), sub.z.end());
        if (wantSurface_ && b.HasNormals()) {
            const analysis::SurfaceSample part = analysis::CollectSurfaceSample(b, firstId, n_);
            s_.surface.position.insert(s_.surface.position.end(), part.position.begin(), part.position.end());
            s_.surface.normal.insert(s_.surface.normal.end(), part.normal.begin(), part.normal.end());
        }
        if (bounds_) AddToHistogram(b, *bounds_, axis_, s_.histogram);
        const Attribute* intensity = b.FindAttribute("intensity");
        for (std::uint64_t id = (firstId + colourStep_ - 1) / colourStep_ * colourStep_; id < firstId + b.Size(); id += colourStep_) {
            const std::size_t i = std::size_t(id - firstId);
            s_.colourPositions.push_back(b.Local(i));
            if (intensity) s_.colourIntensity.push_back(intensity->Get(i));
        }
    }
    // Collective: every rank's samples of its own points, as one pass over all would draw them.
    void Combine(const RankGroup& ranks) {
        framing_.Combine(ranks), radius_.Combine(ranks);
        ConcatenateOnRanks(ranks, s_.guessSubsample.x), ConcatenateOnRanks(ranks, s_.guessSubsample.y);
        ConcatenateOnRanks(ranks, s_.guessSubsample.z);
        if (wantSurface_) ConcatenateOnRanks(ranks, s_.surface.position), ConcatenateOnRanks(ranks, s_.surface.normal);
        if (bounds_) ranks.SumAll(s_.histogram);
        s_.colourIntensity = GatherAllOf<double>(ranks, s_.colourIntensity);
        ConcatenateOnRanks(ranks, s_.colourPositions);
    }
    Samples Finish() {
        for (const Eigen::Vector3f& p : framing_.Positions())
            for (int a = 0; a < 3; ++a) s_.framing[std::size_t(a)].push_back(p[a]);
        s_.radiusQueries = radius_.Positions();
        if (wantSurface_) analysis::WeighSurfaceSample(s_.surface);
        return std::move(s_);
    }

private:
    std::uint64_t n_;
    std::vector<std::uint64_t> framingIds_, radiusIds_;
    IdGather framing_, radius_;
    bool wantSurface_;
    const Bounds* bounds_;
    std::uint64_t colourStep_;
    int axis_ = 0;
    Samples s_;
};

}  // namespace

ColourRange ColourRangeOfSamples(const Samples& s, ColourMode mode, const Eigen::Vector3d& up) {
    if (mode == ColourMode::Intensity) return ColourRangeOf(s.colourIntensity);
    const Eigen::Vector3f u = up.normalized().cast<float>();
    std::vector<double> heights;
    heights.reserve(s.colourPositions.size());
    for (const Eigen::Vector3f& p : s.colourPositions) heights.push_back(double(HeightAlong(u, p.x(), p.y(), p.z())));
    return ColourRangeOf(std::move(heights));
}

Result<void> InputPasses::Passed(const std::string& stage, std::chrono::steady_clock::time_point started) {
    ++passes_;
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    lastDropped_ = dropped_, dropped_ = 0;
    ReportProgress(job_.progress, stage, 1.0);
    return {};
}

namespace {
bool IsLasOrLaz(const std::filesystem::path& input) {
    const std::string extension = io::LowerExtension(input);
    return extension == ".las" || extension == ".laz";
}
}  // namespace

Result<void> InputPasses::SettleColourDepth() {
    for (std::size_t k = 0; k < inputs_.size(); ++k) {
        if (sixteenBitColour_[k] || !fields_.colour || !IsLasOrLaz(inputs_[k])) continue;
        auto sixteen = io::LasColourIsSixteenBit(inputs_[k], {});
        if (!sixteen) return Fail(sixteen.error());
        sixteenBitColour_[k] = *sixteen;
    }
    return {};
}

namespace {
// A block's columns, as a scene of several inputs must match them: "rgb, normals, intensity:uint16".
std::string ColumnsOf(const PointCloud& b) {
    std::string columns = std::string(b.HasColour() ? "rgb" : "no rgb") + (b.HasNormals() ? ", normals" : ", no normals");
    for (const Attribute& a : b.attributes) columns += fmt::format(", {}:{}", a.name, Name(a.Type()));
    return columns;
}
}  // namespace

Result<const PointCloud*> InputPasses::JoinScene(std::size_t input, const PointCloud& block, bool firstOfInput,
                                                 PointCloud& rebased) {
    if (inputs_.size() == 1) return &block;
    if (!inputColourKnown_) inputColour_[input].Merge(MeasureColour(block));
    if (!sceneOrigin_) sceneOrigin_ = block.origin, sceneColumns_ = ColumnsOf(block);
    if (firstOfInput && input > 0)
        if (const std::string columns = ColumnsOf(block); columns != sceneColumns_)
            return Fail(fmt::format("{}: out of core, several inputs need the same columns: it has ({}), {} has ({})",
                                    inputs_[input].string(), columns, inputs_[0].string(), sceneColumns_));
    if (block.origin == *sceneOrigin_) return &block;
    // As PointCloud::Append re-bases them: in double, rounded once to float.
    rebased = block;
    rebased.origin = *sceneOrigin_;
    const Eigen::Vector3d shift = block.origin - *sceneOrigin_;
    for (std::size_t i = 0; i < block.Size(); ++i) {
        rebased.x[i] = float(double(block.x[i]) + shift.x());
        rebased.y[i] = float(double(block.y[i]) + shift.y());
        rebased.z[i] = float(double(block.z[i]) + shift.z());
    }
    return &rebased;
}

Result<void> InputPasses::SettleColourDepthOnRanks(const RankGroup& ranks) {
    LUCENT_CHECK(inputs_.size() == 1);  // ranks split one file's records
    if (sixteenBitColour_[0] || !fields_.colour || !IsLasOrLaz(input_)) return {};  // alike on every rank
    io::ReadOptions mine;
    mine.firstRecord = firstRecord_, mine.endRecord = endRecord_;
    auto sixteen = io::LasColourIsSixteenBit(input_, mine);
    LUCENT_TRY(ranks.Agree(sixteen ? Result<void>() : Result<void>(Fail(sixteen.error()))));
    std::uint64_t any = *sixteen ? 1 : 0;
    ranks.SumAll(std::span(&any, 1));
    sixteenBitColour_[0] = any > 0;
    return {};
}

Result<void> InputPasses::KeepPositions(const std::filesystem::path& folder) {
    LUCENT_TRY(positions_.Open(folder));
    keepPositions_ = true, positionsKept_ = false;
    return {};
}

void InputPasses::DropPositions() {
    positions_.Close();
    keepPositions_ = positionsKept_ = false;
}

Result<void> InputPasses::PositionsFile::Open(const std::filesystem::path& folder) {
    auto file = io::TemporaryFile::Create(folder);
    if (!file) return Fail(file.error());
    file_ = std::move(*file);
    points_ = 0;
    return {};
}

Result<void> InputPasses::PositionsFile::Append(const PointCloud& finite) {
    if (points_ == 0) origin_ = finite.origin;
    buffer_.resize(3 * finite.Size());
    for (std::size_t i = 0; i < finite.Size(); ++i)
        buffer_[3 * i] = finite.x[i], buffer_[3 * i + 1] = finite.y[i], buffer_[3 * i + 2] = finite.z[i];
    LUCENT_TRY(file_.WriteAt(points_ * 12, std::as_bytes(std::span(buffer_))));
    points_ += finite.Size();
    return {};
}

Result<void> InputPasses::PositionsFile::AppendInterleaved(std::span<const float> xyz, const Eigen::Vector3d& origin) {
    if (points_ == 0) origin_ = origin;
    LUCENT_TRY(file_.WriteAt(points_ * 12, std::as_bytes(xyz)));
    points_ += xyz.size() / 3;
    return {};
}

Result<void> InputPasses::PositionsFile::ReadInterleaved(std::uint64_t first, std::span<float> xyz) const {
    return file_.ReadAt(first * 12, std::as_writable_bytes(xyz));
}

Result<void> InputPasses::GatherPositions(const RankGroup& ranks, const std::filesystem::path& folder) {
    std::uint64_t kept[2] = {positionsKept_ ? 1u : 0u, 1};
    ranks.SumAll(kept);
    if (kept[0] != kept[1]) {  // some rank had no room: the passes parse the input
        DropPositions();
        return {};
    }
    const std::uint64_t mine = positions_.Points();
    const std::vector<std::uint64_t> counts = GatherAllOf<std::uint64_t>(ranks, std::span(&mine, 1));
    PositionsFile whole;
    Result<void> opened = whole.Open(folder);
    LUCENT_TRY(ranks.Agree(opened));
    constexpr std::uint64_t kPiece = std::uint64_t(1) << 20;  // points per broadcast: 12 MiB
    std::vector<float> piece;
    Result<void> status;
    for (int r = 0; r < ranks.Count(); ++r) {
        for (std::uint64_t first = 0; first < counts[std::size_t(r)]; first += kPiece) {
            const std::uint64_t n = std::min(kPiece, counts[std::size_t(r)] - first);
            piece.resize(std::size_t(3 * n));
            if (r == ranks.Rank() && status) status = positions_.ReadInterleaved(first, piece);
            ranks.Broadcast(std::as_writable_bytes(std::span(piece)), r);
            // The origin is the file's, alike on every rank.
            if (status) status = whole.AppendInterleaved(piece, positions_.Origin());
        }
        ReportProgress(job_.progress, "out of core: sharing the positions", double(r + 1) / double(ranks.Count()));
    }
    LUCENT_TRY(ranks.Agree(status));
    positions_ = std::move(whole);
    positionsKept_ = true;
    return {};
}

Result<void> InputPasses::PositionsFile::Read(std::uint64_t first, PointCloud& block) const {
    constexpr std::uint64_t kPoints = std::uint64_t(1) << 20;
    const std::size_t n = std::size_t(std::min(kPoints, points_ - first));
    buffer_.resize(3 * n);
    LUCENT_TRY(file_.ReadAt(first * 12, std::as_writable_bytes(std::span(buffer_))));
    block.origin = origin_;
    block.x.resize(n), block.y.resize(n), block.z.resize(n);
    for (std::size_t i = 0; i < n; ++i) block.x[i] = buffer_[3 * i], block.y[i] = buffer_[3 * i + 1], block.z[i] = buffer_[3 * i + 2];
    return {};
}

bool RecordsCountedAhead(const std::filesystem::path& input) {
    const std::string ext = io::LowerExtension(input);
    return ext == ".ply" || ext == ".las" || ext == ".laz";
}

Result<std::uint64_t> CountRecords(std::span<const std::filesystem::path> inputs, const JobControl& job,
                                   const RankGroup* ranks) {
    std::uint64_t records = 0;
    Result<void> counted;
    for (const auto& input : inputs) {
        if (RecordsCountedAhead(input)) {
            records += EstimatePointCount({&input, 1});
            continue;
        }
        io::ReadOptions options;
        options.warn = [&](std::string_view w) { job.Warn(w); };
        options.progress = [&](std::string_view stage, double f) { ReportProgress(job.progress, stage, f); };
        auto rows = io::TextRowCount(input, options);
        if (!rows) {
            counted = Fail(rows.error());
            break;
        }
        records += *rows;
    }
    if (ranks) counted = ranks->Agree(counted);
    if (!counted) return Fail(counted.error());
    return records;
}

Result<void> KeepPositionsWhereRoom(InputPasses& in, const MemoryPlan& plan, const JobControl& job) {
    if (plan.tempFolder.empty()) return {};
    constexpr std::uint64_t kMargin = std::uint64_t(256) << 20;
    if (auto room = io::CheckFreeSpace(plan.tempFolder / "positions", 12 * plan.points + kMargin); !room) {
        job.Note(fmt::format("out of core: no room to keep the positions ({}); every pass parses the input", room.error()));
        return {};
    }
    return in.KeepPositions(plan.tempFolder);
}

void AddToHistogram(const PointCloud& b, const Bounds& bounds, int axis, std::vector<std::uint64_t>& histogram) {
    const std::vector<float>& along = axis == 0 ? b.x : axis == 1 ? b.y : b.z;
    for (const float v : along) ++histogram[HistogramBin(v, bounds, axis)];
}

Result<CloudSummary> Summarise(InputPasses& in) {
    Summariser s;
    LUCENT_TRY(in.Run("out of core: counting", [&](const PointCloud& b, std::uint64_t) -> Result<void> {
        s.Visit(b);
        return {};
    }));
    return s.Summary();
}

Result<std::pair<CloudSummary, Samples>> SummariseAndSample(InputPasses& in, std::uint64_t expectedPoints, bool wantSurface,
                                                            bool wantHistogram) {
    if (wantHistogram) {  // it needs the bounds first
        auto c = Summarise(in);
        if (!c) return Fail(c.error());
        auto samples = DrawSamples(in, *c, wantSurface);
        if (!samples) return Fail(samples.error());
        return std::pair{*c, std::move(*samples)};
    }
    Summariser summariser;
    std::optional<Sampler> sampler;
    LUCENT_TRY(in.Run("out of core: counting and sampling", [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
        summariser.Visit(b);
        if (!sampler) sampler.emplace(expectedPoints, b.origin, wantSurface, nullptr);
        sampler->Visit(b, firstId);
        return {};
    }));
    const CloudSummary& c = summariser.Summary();
    if (c.points != expectedPoints || !sampler) {
        // Not the header's count (points left out as not finite): the samples again, by the
        // ids of the finite points.
        auto samples = DrawSamples(in, c, wantSurface);
        if (!samples) return Fail(samples.error());
        return std::pair{c, std::move(*samples)};
    }
    return std::pair{c, sampler->Finish()};
}

Result<std::pair<CloudSummary, Samples>> SummariseAndSampleOnRanks(InputPasses& in, std::uint64_t records, bool wantSurface,
                                                                   const RankGroup& ranks,
                                                                   const std::filesystem::path& positionsFolder) {
    const std::uint64_t P = std::uint64_t(ranks.Count()), rank = std::uint64_t(ranks.Rank());
    const std::uint64_t first = records * rank / P, end = records * (rank + 1) / P;
    // The ids the records would have if every point were finite (checked below).
    in.ReadRecords(first, end, first);
    LUCENT_TRY(in.SettleColourDepthOnRanks(ranks));
    Summariser summariser;
    std::optional<Sampler> sampler;
    Result<void> read = in.Run("out of core: counting and sampling this rank's records",
                               [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
                                   summariser.Visit(b);
                                   if (!sampler) sampler.emplace(records, b.origin, wantSurface, nullptr);
                                   sampler->Visit(b, firstId);
                                   return {};
                               });
    if (read && !sampler) read = Fail(in.Input().string() + ": a rank's share of the records had no points");
    LUCENT_TRY(ranks.Agree(read));
    const std::uint64_t finite = summariser.Summary().points;
    const std::vector<std::uint64_t> finiteOf = GatherAllOf<std::uint64_t>(ranks, std::span(&finite, 1));
    summariser.Combine(ranks);
    const CloudSummary& c = summariser.Summary();
    LUCENT_TRY(in.GatherPositions(ranks, positionsFolder));
    InputPasses::RankRecords split{first, end, 0, {0}};
    for (std::size_t r = 0; r < finiteOf.size(); ++r) split.idStarts.push_back(split.idStarts.back() + finiteOf[r]);
    split.firstId = split.idStarts[std::size_t(rank)];
    in.SetSplit(split);
    std::optional<Samples> samples;
    if (c.points == records) {
        sampler->Combine(ranks);
        samples = sampler->Finish();
    } else {
        // Points left out as not finite: the ids are the finite points' (a prefix sum of
        // the ranks' counts), and the samples are drawn again by them.
        in.ReadRecords(first, end, split.firstId);
        Sampler again(c.points, c.origin, wantSurface, &c.bounds);
        Result<void> sampled = in.Run("out of core: sampling this rank's records", [&](const PointCloud& b, std::uint64_t id) -> Result<void> {
            again.Visit(b, id);
            return {};
        });
        LUCENT_TRY(ranks.Agree(sampled));
        again.Combine(ranks);
        samples = again.Finish();
    }
    in.ReadWhole();
    return std::pair{c, std::move(*samples)};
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

namespace {
// Floats as unsigned keys in the same order (negative ones reversed below the positive).
std::uint32_t OrderedKey(float f) {
    const auto u = std::bit_cast<std::uint32_t>(f);
    return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}
float FromOrderedKey(std::uint32_t k) { return std::bit_cast<float>((k & 0x80000000u) ? (k & 0x7fffffffu) : ~k); }
}  // namespace

std::pair<float, float> SlabGrid::CoordinatesOf(std::int64_t c0, std::int64_t c1) const {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    // The least finite float whose cell is at least c (all of them where c <= 0; none,
    // +inf, where c >= cells).
    const auto firstAtLeast = [&](std::int64_t c) {
        if (c <= 0) return -kInf;
        if (c >= cells_) return kInf;
        std::uint32_t below = OrderedKey(-std::numeric_limits<float>::max()), atLeast = OrderedKey(std::numeric_limits<float>::max());
        while (atLeast - below > 1) {  // cellOf(below) < c <= cellOf(atLeast)
            const std::uint32_t mid = below + (atLeast - below) / 2;
            (CellOf(FromOrderedKey(mid)) >= c ? atLeast : below) = mid;
        }
        return FromOrderedKey(atLeast);
    };
    return {firstAtLeast(c0), firstAtLeast(c1)};
}

std::uint64_t SlabGrid::PointsIn(const std::vector<std::uint64_t>& histogram, const Bounds& bounds, std::int64_t c0,
                                 std::int64_t c1) const {
    c0 = std::max<std::int64_t>(c0, 0), c1 = std::min(c1, cells_);
    if (c1 <= c0) return 0;
    std::uint64_t sum = 0;
    const std::size_t last = HistogramBin(float(Edge(c1)), bounds, axis_);
    for (std::size_t b = HistogramBin(float(Edge(c0)), bounds, axis_); b <= last; ++b) sum += histogram[b];
    return sum;
}

Result<std::vector<std::pair<std::int64_t, std::int64_t>>> SlabGrid::Plan(const std::vector<std::uint64_t>& histogram,
                                                                          const Bounds& bounds, std::int64_t halo,
                                                                          std::uint64_t maxPoints, std::int64_t first) const {
    const auto pointsIn = [&](std::int64_t c0, std::int64_t c1) { return PointsIn(histogram, bounds, c0, c1); };
    std::vector<std::pair<std::int64_t, std::int64_t>> slabs;
    for (std::int64_t c0 = std::max<std::int64_t>(first, 0); c0 < cells_;) {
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

Result<Slab> LoadSlab(InputPasses& in, const SlabGrid& grid, std::int64_t h0, std::int64_t h1, const std::string& stage,
                      std::uint64_t expected) {
    Slab slab;
    PointCloud& p = slab.points;
    p.x.reserve(std::size_t(expected)), p.y.reserve(std::size_t(expected)), p.z.reserve(std::size_t(expected));
    slab.ids.reserve(std::size_t(expected));
    const auto [low, high] = grid.CoordinatesOf(h0, h1);
    // A block's points in the slab, compacted without a branch (each written, kept where
    // in) into scratch columns small enough to stay in cache, then appended: position i
    // of the block is at x[i * step].
    constexpr std::size_t kChunk = 4096;
    std::array<float, kChunk> sx, sy, sz;
    std::array<std::uint64_t, kChunk> sid;
    const auto takeBlock = [&](const float* x, const float* y, const float* z, std::size_t step, std::size_t n,
                               std::uint64_t firstId) {
        const float* along = grid.Axis() == 0 ? x : grid.Axis() == 1 ? y : z;
        for (std::size_t c0 = 0; c0 < n; c0 += kChunk) {
            const std::size_t c1 = std::min(n, c0 + kChunk);
            std::size_t kept = 0;
            for (std::size_t i = c0; i < c1; ++i) {
                sx[kept] = x[i * step], sy[kept] = y[i * step], sz[kept] = z[i * step], sid[kept] = firstId + i;
                const float v = along[i * step];
                kept += (v >= low) & (v < high);
            }
            p.x.insert(p.x.end(), sx.begin(), sx.begin() + std::ptrdiff_t(kept));
            p.y.insert(p.y.end(), sy.begin(), sy.begin() + std::ptrdiff_t(kept));
            p.z.insert(p.z.end(), sz.begin(), sz.begin() + std::ptrdiff_t(kept));
            slab.ids.insert(slab.ids.end(), sid.begin(), sid.begin() + std::ptrdiff_t(kept));
        }
    };
    if (in.PositionsKept()) {  // straight from the file's interleaved positions
        LUCENT_TRY(in.RunInterleaved(stage, [&](std::span<const float> xyz, std::uint64_t firstId,
                                                const Eigen::Vector3d& origin) -> Result<void> {
            if (p.Empty()) p.origin = origin;
            takeBlock(xyz.data(), xyz.data() + 1, xyz.data() + 2, 3, xyz.size() / 3, firstId);
            return {};
        }));
        return slab;
    }
    LUCENT_TRY(in.Run(stage, [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
        if (p.Empty()) p.origin = b.origin;
        takeBlock(b.x.data(), b.y.data(), b.z.data(), 1, b.Size(), firstId);
        return {};
    }));
    return slab;
}

Result<Samples> DrawSamples(InputPasses& in, const CloudSummary& c, bool wantSurface) {
    Sampler sampler(c.points, c.origin, wantSurface, &c.bounds);
    LUCENT_TRY(in.Run("out of core: sampling", [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
        sampler.Visit(b, firstId);
        return {};
    }));
    return sampler.Finish();
}

Result<double> DefaultRadiusOutOfCore(InputPasses& in, const CloudSummary& c, Samples& s, int threads) {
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
    const bool histogram = s.histogram.empty();
    if (histogram) s.histogram.assign(kHistogramBins, 0);
    const int axis = LongestAxis(c.bounds);
    LUCENT_TRY(in.RunPositions("out of core: radius sample", [&](const PointCloud& b, std::uint64_t firstId) -> Result<void> {
        if (histogram) AddToHistogram(b, c.bounds, axis, s.histogram);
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
    io::PointFields fields = io::PointFields::None();  // positions and normals only
    fields.normals = true;
    InputPasses in(input, job, fields);
    auto passed = SummariseAndSample(in, EstimatePointCount({&input, 1}), true, false);
    if (!passed) return Fail(passed.error());
    const auto& [summary, samples] = *passed;
    if (!summary.hasNormals) return Fail(input.string() + ": out of core needs normals in the file (lucent normals writes them)");
    OrientationsOfFile result;
    result.droppedPoints = in.Dropped();
    analysis::OrientationOptions options;  // as OrientationsOf: the convention of a file that is no depth image
    options.givenUp = givenUp;
    result.orientations = analysis::AnalyseOrientations(samples.surface, options);
    result.points = summary.points;
    result.passes = in.Count();
    result.peakAnonymousBytes = in.PeakAnonymous();
    return result;
}

}  // namespace lucent::pipelines
