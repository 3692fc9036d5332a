#pragma once
// The passes an out-of-core job makes over its input file, and the statistics of the
// whole cloud they gather from the same points and samples (by global id) the in-core
// job uses, so that both give the same numbers. Shared by OutOfCoreRender and
// OutOfCoreNormals; not a stable API.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lucent/analysis/Orientations.h"
#include "lucent/analysis/SurfaceSample.h"
#include "lucent/core/Colourize.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/io/PointFields.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/TemporaryFile.h"
#include "lucent/pipelines/Clipping.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/RankGroup.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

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
    // `fields`: the columns the passes use besides positions (the reader skips the rest;
    // layered LAZ does not decode their layers).
    InputPasses(const std::filesystem::path& input, const JobControl& job, const io::PointFields& fields = {})
        : InputPasses(std::span(&input, 1), job, fields) {}
    // Several inputs, one scene (as pipelines::LoadScene appends them): read one after the
    // other, ids continuing, every block placed at the first input's origin; each input
    // must have the columns of the first (a pass fails naming it otherwise).
    InputPasses(std::span<const std::filesystem::path> inputs, const JobControl& job, const io::PointFields& fields = {})
        : inputs_(inputs.begin(), inputs.end()), input_(inputs_.front()), job_(job), fields_(fields),
          sixteenBitColour_(inputs.size()), inputColour_(inputs.size()) {}
    // One pass: visit(block, firstId) for each block of finite points.
    template <class F>
    Result<void> Run(const std::string& stage, F&& visit) {
        const auto started = std::chrono::steady_clock::now();
        LUCENT_TRY(SettleColourDepth());
        io::ReadOptions options;
        options.fields = fields_;
        std::size_t input = 0;
        const double inputs = double(inputs_.size());
        options.progress = [&](std::string_view, double f) { ReportProgress(job_.progress, stage, (double(input) + f) / inputs); };
        // A reader's warnings, once each as the in-core read says them (not once a pass).
        options.warn = [&](std::string_view w) {
            if (warned_.insert(std::string(w)).second) job_.Warn(w);
        };
        options.firstRecord = firstRecord_, options.endRecord = endRecord_;
        std::uint64_t nextId = firstId_;  // the finite points'
        std::uint64_t nextKept = 0;       // the points the clip keeps
        PointCloud scratch, coloured, clipped, rebased;
        std::vector<char> kept;
        std::vector<std::uint64_t> keptAt;
        const bool keep = keepPositions_, recordIds = clip_.Active() && !globalIdsKnown_;
        if (recordIds) globalIds_.clear();
        auto keepThenVisit = [&](const PointCloud& finite, std::uint64_t firstId) -> Result<void> {
            if (keep) LUCENT_TRY(positions_.Append(finite));
            if (!colourBlocks_) return visit(finite, firstId);
            coloured = finite;
            if (auto done = ColourizeInRange(coloured, colourMode_, colourRange_, PackRgb(200, 200, 200), colourUp_); !done)
                return Fail(inputs_[input].string() + ": " + done.error());
            return visit(coloured, firstId);
        };
        // A clip: the kept points visited as a cloud of their own, numbered in file order.
        auto clipThenVisit = [&](const PointCloud& finite, std::uint64_t firstId) -> Result<void> {
            if (!clip_.Active()) return keepThenVisit(finite, firstId);
            kept = KeptMask(finite, clip_);
            keptAt.clear();
            const bool all = std::find(kept.begin(), kept.end(), char(0)) == kept.end();
            if (!all) CopyKeptPoints(finite, kept, clipped, {}, keptAt);
            const PointCloud& visited = all ? finite : clipped;
            if (recordIds)
                for (std::size_t i = 0; i < visited.Size(); ++i) globalIds_.push_back(firstId + (all ? i : keptAt[i]));
            const std::uint64_t first = nextKept;
            nextKept += visited.Size();
            return visited.Size() ? keepThenVisit(visited, first) : Result<void>();
        };
        for (bool first = true; input < inputs_.size(); ++input, first = true) {
            options.sixteenBitColour = sixteenBitColour_[input];
            auto streamed = io::StreamPointCloud(inputs_[input], options, [&](const PointCloud& block, std::uint64_t) -> Result<void> {
                if (IsCancelled(job_.cancel)) return Fail("cancelled");
                auto joined = JoinScene(input, block, std::exchange(first, false), rebased);
                if (!joined) return Fail(joined.error());
                const std::uint64_t before = nextId;
                auto visited = VisitFinite(**joined, nextId, scratch, clipThenVisit);
                dropped_ += block.Size() - (nextId - before);
                peakAnonymous_ = std::max(peakAnonymous_, AnonymousResidentBytes());
                return visited;
            });
            if (!streamed) return streamed;
        }
        if (inputs_.size() > 1) inputColourKnown_ = true;
        if (keep) keepPositions_ = false, positionsKept_ = true;
        if (clip_.Active()) clipped_ = nextId - firstId_ - nextKept;
        if (recordIds) {
            globalIdsKnown_ = true;
            if (clipped_ == 0) std::vector<std::uint64_t>().swap(globalIds_);  // ids are the indices
        }
        return Passed(stage, started);
    }
    // A pass that needs the positions only (x, y, z, origin): from the copy KeepPositions
    // made, where there is one, else from the input.
    template <class F>
    Result<void> RunPositions(const std::string& stage, F&& visit) {
        if (!positionsKept_) return Run(stage, std::forward<F>(visit));
        const auto started = std::chrono::steady_clock::now();
        PointCloud block;
        for (std::uint64_t first = 0; first < positions_.Points();) {
            if (IsCancelled(job_.cancel)) return Fail("cancelled");
            LUCENT_TRY(positions_.Read(first, block));
            LUCENT_TRY(visit(block, first));
            first += block.Size();
            peakAnonymous_ = std::max(peakAnonymous_, AnonymousResidentBytes());
            ReportProgress(job_.progress, stage, double(first) / double(positions_.Points()));
        }
        return Passed(stage, started);
    }
    // A pass over the kept positions as the file holds them, without the copy into
    // columns: visit(xyz, firstId, origin), xyz interleaved (x, y, z offsets from origin).
    // Only after a Run that kept them (PositionsKept()).
    template <class F>
    Result<void> RunInterleaved(const std::string& stage, F&& visit) {
        const auto started = std::chrono::steady_clock::now();
        constexpr std::uint64_t kPoints = std::uint64_t(1) << 20;
        std::vector<float> xyz;
        for (std::uint64_t first = 0; first < positions_.Points();) {
            if (IsCancelled(job_.cancel)) return Fail("cancelled");
            xyz.resize(std::size_t(3 * std::min(kPoints, positions_.Points() - first)));
            LUCENT_TRY(positions_.ReadInterleaved(first, xyz));
            LUCENT_TRY(visit(std::span<const float>(xyz), first, positions_.Origin()));
            first += xyz.size() / 3;
            peakAnonymous_ = std::max(peakAnonymous_, AnonymousResidentBytes());
            ReportProgress(job_.progress, stage, double(first) / double(positions_.Points()));
        }
        return Passed(stage, started);
    }
    // The next Run also writes the finite points' positions (12 bytes each) to a nameless
    // temporary file in `folder`, for the RunPositions after it: reading them back costs
    // a fraction of parsing the input again. DropPositions gives the disk space back.
    Result<void> KeepPositions(const std::filesystem::path& folder);
    void DropPositions();
    const std::filesystem::path& Input() const { return input_; }  // the first
    std::span<const std::filesystem::path> Inputs() const { return inputs_; }
    // With several inputs, after a pass: each input's colour columns (all its points, as
    // pipelines::LoadScene judges each input's default colour).
    const std::vector<ColourStats>& InputColours() const { return inputColour_; }
    // The next Runs' blocks come with rgba coloured by `mode` (class, intensity or height:
    // the ramps stretched over `range`, the whole cloud's, and height along `up`), so
    // each block is coloured alone as the whole cloud would colour its points.
    void ColourBlocks(ColourMode mode, const ColourRange& range, const Eigen::Vector3d& up) {
        colourBlocks_ = true, colourMode_ = mode, colourRange_ = range, colourUp_ = up;
    }
    // The next Runs read only the records [first, end) of the file (an MPI rank's share),
    // whose finite points have the global ids from firstId on; ReadWhole: every record again.
    void ReadRecords(std::uint64_t first, std::uint64_t end, std::uint64_t firstId) {
        firstRecord_ = first, endRecord_ = end, firstId_ = firstId;
    }
    void ReadWhole() { ReadRecords(0, ~std::uint64_t(0), 0); }
    // The next Runs visit only the points `clip` keeps (one process), numbered from 0 in
    // file order: the indices of the in-core render's clipped cloud, which its samples,
    // statistics and density go by. The first such Run records each kept point's finite
    // id (GlobalIds: 8 bytes a kept point), which its subsets and draws go by.
    void Clip(const ClipRegion& clip) { clip_ = clip, globalIdsKnown_ = false, globalIds_.clear(); }
    // Empty where the clip removed nothing (or there is none): a point's id is its index.
    std::span<const std::uint64_t> GlobalIds() const { return globalIds_; }
    // The finite points the clip removed on the last pass.
    std::uint64_t Clipped() const { return clipped_; }
    // Collective, before the first Run of each rank's records: a LAS/LAZ file's colour
    // depth, each rank scanning only its records and the answers OR-ed (the whole file's).
    Result<void> SettleColourDepthOnRanks(const RankGroup& ranks);
    // The ranks' split, once SummariseAndSampleOnRanks made it: this rank's records, its
    // first id, and every rank's first id (P + 1 entries, the last the finite count).
    struct RankRecords {
        std::uint64_t first = 0, end = 0, firstId = 0;
        std::vector<std::uint64_t> idStarts;
    };
    const RankRecords& Split() const { return split_; }
    void SetSplit(RankRecords split) { split_ = std::move(split); }
    bool PositionsKept() const { return positionsKept_; }
    // Collective, after a Run of each rank's records that kept the positions: every rank's
    // kept positions become the whole cloud's, in id order (rank by rank, each broadcast
    // in bounded pieces), for the RunPositions after it. Where not every rank kept them,
    // none does (the passes parse the input).
    Result<void> GatherPositions(const RankGroup& ranks, const std::filesystem::path& folder);
    // Takes a sample of the anonymous memory between passes too (a group's buffer).
    void SampleMemory() { peakAnonymous_ = std::max(peakAnonymous_, AnonymousResidentBytes()); }
    std::uint64_t PeakAnonymous() const { return peakAnonymous_; }
    int Count() const { return passes_; }
    double Seconds() const { return seconds_; }  // in the passes, visits included
    // Points of the last pass left out for non-finite coordinates.
    std::uint64_t Dropped() const { return lastDropped_; }

private:
    Result<void> Passed(const std::string& stage, std::chrono::steady_clock::time_point started);
    // The positions, interleaved, in a temporary file.
    class PositionsFile {
    public:
        Result<void> Open(const std::filesystem::path& folder);
        Result<void> Append(const PointCloud& finite);
        Result<void> AppendInterleaved(std::span<const float> xyz, const Eigen::Vector3d& origin);
        Result<void> ReadInterleaved(std::uint64_t first, std::span<float> xyz) const;
        Result<void> Read(std::uint64_t first, PointCloud& block) const;  // the next ~1M, with the origin
        std::uint64_t Points() const { return points_; }
        const Eigen::Vector3d& Origin() const { return origin_; }
        void Close() { file_ = io::TemporaryFile(), points_ = 0; }

    private:
        io::TemporaryFile file_;
        std::uint64_t points_ = 0;
        Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
        mutable std::vector<float> buffer_;
    };
    // LAS/LAZ with colour: each file's colour depth, scanned once before the first pass
    // rather than by every pass's stream (for an 8-bit file, a whole read each).
    Result<void> SettleColourDepth();
    // Block of input `input` as the scene's (the block itself, or `rebased` at the first
    // input's origin); fails where its columns are not the first input's.
    Result<const PointCloud*> JoinScene(std::size_t input, const PointCloud& block, bool firstOfInput, PointCloud& rebased);

    std::vector<std::filesystem::path> inputs_;
    const std::filesystem::path& input_;
    const JobControl& job_;
    io::PointFields fields_;
    std::vector<std::optional<bool>> sixteenBitColour_;  // per input
    std::vector<ColourStats> inputColour_;              // per input, with several
    bool inputColourKnown_ = false;
    // The first input's first block: the scene's origin and columns.
    std::optional<Eigen::Vector3d> sceneOrigin_;
    std::string sceneColumns_;
    PositionsFile positions_;
    bool keepPositions_ = false, positionsKept_ = false, colourBlocks_ = false;
    ColourMode colourMode_ = ColourMode::Rgb;
    ColourRange colourRange_;
    Eigen::Vector3d colourUp_ = Eigen::Vector3d::UnitZ();
    std::uint64_t firstRecord_ = 0, endRecord_ = ~std::uint64_t(0), firstId_ = 0;
    RankRecords split_;
    ClipRegion clip_;
    bool globalIdsKnown_ = false;
    std::vector<std::uint64_t> globalIds_;
    std::uint64_t clipped_ = 0;
    std::uint64_t peakAnonymous_ = 0;
    int passes_ = 0;
    std::set<std::string> warned_;
    double seconds_ = 0;
    std::uint64_t dropped_ = 0, lastDropped_ = 0;
};

// Below this many records a rank, every rank reads the whole file (the split gains nothing).
inline constexpr std::uint64_t kRecordsPerRankToSplit = 4096;
// Whether the file's header counts its records (binary PLY, LAS, LAZ); a text file's
// count from its size (EstimatePointCount) is only an estimate.
bool RecordsCountedAhead(const std::filesystem::path& input);
// The records the passes over `inputs` number: the headers' counts (binary PLY, LAS,
// LAZ), and a text file's rows, which its first pass counts (parsing every line, once a
// process: the first pass a read in blocks makes anyway). A record range (a rank's
// share) of a text file then starts near its first row (io::StreamText's marks).
// With `ranks` (collective) every rank gets the lowest failing rank's error.
Result<std::uint64_t> CountRecords(std::span<const std::filesystem::path> inputs, const JobControl& job = {},
                                   const RankGroup* ranks = nullptr);
// Whether `records` (CountRecords) are split across `ranks`: more than one rank, enough
// records each.
inline bool SplitsAcrossRanks(std::uint64_t records, const RankGroup* ranks) {
    return ranks && ranks->Count() > 1 && records >= kRecordsPerRankToSplit * std::uint64_t(ranks->Count());
}

// KeepPositions in the plan's temporary folder where it has room for them (a note says
// so where not); nothing without a folder.
Result<void> KeepPositionsWhereRoom(InputPasses& in, const MemoryPlan& plan, const JobControl& job);

// Pass 1: what the whole cloud says of itself.
struct CloudSummary {
    std::uint64_t points = 0;  // finite
    Bounds bounds;             // offsets from origin
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    CoordinateSystem crs;
    ColourStats colour;
    bool hasNormals = false, hasColour = false;
};
Result<CloudSummary> Summarise(InputPasses& in);

// Pass 2: the samples the in-core render draws by global id.
struct Samples {
    std::array<std::vector<float>, 3> framing;  // FramingSampleIds' positions, in its order
    PointCloud guessSubsample;                  // NeighbourDistanceSubsample of the whole
    std::vector<std::uint64_t> radiusIds;       // DefaultRadiusSampleIds
    std::vector<Eigen::Vector3f> radiusQueries; // ... and their positions, in its order
    analysis::SurfaceSample surface;            // SampleSurface of the whole
    std::vector<std::uint64_t> histogram;       // points per slice of the longest axis
    // The colour ramps' sample (every ColourSampleStep-th id), in id order: the intensity
    // where the file has the column, and the positions, for the height along up.
    std::vector<double> colourIntensity;
    std::vector<Eigen::Vector3f> colourPositions;
};

// The stretch of an intensity or height ramp over the whole cloud (the in-core
// Colourize's), from the samples; `up` for the height.
ColourRange ColourRangeOfSamples(const Samples& s, ColourMode mode, const Eigen::Vector3d& up);

inline constexpr std::size_t kHistogramBins = 1 << 16;
int LongestAxis(const Bounds& b);
// The bin of a coordinate along `axis` among kHistogramBins over the bounds.
std::size_t HistogramBin(float v, const Bounds& b, int axis);

// Slabs of a grid's cells along `axis` (cell size `cellSize` from bounds.min, as
// NeighbourGrid places them), for work done slab by slab with a halo of `halo` cells on
// each side. Cells(): how many along the axis; CellOf: a coordinate's cell, clamped as
// the grid clamps it.
class SlabGrid {
public:
    SlabGrid(const Bounds& bounds, int axis, double cellSize);
    std::int64_t Cells() const { return cells_; }
    std::int64_t CellOf(float v) const {  // clamped before the cast, so no coordinate overflows it
        return std::int64_t(std::floor(std::clamp((double(v) - lo_) * inv_, 0.0, double(cells_ - 1))));
    }
    int Axis() const { return axis_; }
    // Where cell k starts along the axis.
    double Edge(std::int64_t k) const { return lo_ + double(k) * cellSize_; }
    // The coordinates along the axis whose cells lie in [c0, c1): every finite v with
    // first <= v < second (CellOf is monotone, so they are an interval; found by bisecting
    // the floats), for a test without the division and floor.
    std::pair<float, float> CoordinatesOf(std::int64_t c0, std::int64_t c1) const;
    // At most how many points cells [c0, c1) hold, by the histogram (clamped to the grid).
    std::uint64_t PointsIn(const std::vector<std::uint64_t>& histogram, const Bounds& bounds, std::int64_t c0,
                           std::int64_t c1) const;
    // Consecutive slabs [c0, c1) covering every cell, each as wide as its points with the
    // halo stay within maxPoints by the histogram's count (an upper bound); fails when one
    // cell with its halo holds more. From cell `first` on (the slabs before it done).
    Result<std::vector<std::pair<std::int64_t, std::int64_t>>> Plan(const std::vector<std::uint64_t>& histogram,
                                                                    const Bounds& bounds, std::int64_t halo,
                                                                    std::uint64_t maxPoints, std::int64_t first = 0) const;

private:
    int axis_;
    double lo_, cellSize_, inv_;
    std::int64_t cells_;
};

// The positions and global ids of the points in cells [h0, h1) of the slab grid, in id
// order (so a grid of them has the whole cloud's first point per cell).
struct Slab {
    PointCloud points;  // positions only
    std::vector<std::uint64_t> ids;
};
// `expected`: about how many it holds (the histogram's bound), reserved up front.
Result<Slab> LoadSlab(InputPasses& in, const SlabGrid& grid, std::int64_t h0, std::int64_t h1, const std::string& stage,
                      std::uint64_t expected = 0);

// Pass 2 (wantSurface: the surface sample too, for up and orientations).
Result<Samples> DrawSamples(InputPasses& in, const CloudSummary& c, bool wantSurface);
// Passes 1 and 2 in one, drawing the samples for the count the header gives: where the
// finite points are fewer (or wantHistogram), pass 2 runs again on its own. Without
// wantHistogram the samples' histogram is empty (DefaultRadiusOutOfCore fills it).
Result<std::pair<CloudSummary, Samples>> SummariseAndSample(InputPasses& in, std::uint64_t expectedPoints, bool wantSurface,
                                                            bool wantHistogram);
// Passes 1 and 2 split across ranks by records (each rank reads `records` / P of them):
// every rank gets the whole cloud's summary and samples, the same as SummariseAndSample's
// in one process, from the same points by global id. The finite points are counted and
// their ids given by a prefix sum over the ranks; where some were not finite, each rank
// draws the samples again by those ids. Positions kept by this pass are gathered
// (InputPasses::GatherPositions). Leaves `in` reading every record again.
Result<std::pair<CloudSummary, Samples>> SummariseAndSampleOnRanks(InputPasses& in, std::uint64_t records, bool wantSurface,
                                                                   const RankGroup& ranks,
                                                                   const std::filesystem::path& positionsFolder);

// Adds a block's points to a histogram of kHistogramBins along `axis` of `bounds`.
void AddToHistogram(const PointCloud& b, const Bounds& bounds, int axis, std::vector<std::uint64_t>& histogram);

// Pass 3: the 20-neighbour radius of the radius sample, as index::DefaultRadius finds it
// (and EstimateNormals' default radius, the same median), from the points near the sample;
// and the histogram, in the same pass, when the samples have none.
Result<double> DefaultRadiusOutOfCore(InputPasses& in, const CloudSummary& c, Samples& s, int threads);

// `lucent planes` on a file larger than memory: the surface sample drawn in passes, the
// orientations the in-core analysis finds (the file must have normals). points: finite.
struct OrientationsOfFile {
    analysis::SceneOrientations orientations;
    std::uint64_t points = 0;
    std::uint64_t droppedPoints = 0;
    int passes = 0;
    std::uint64_t peakAnonymousBytes = 0;
};
Result<OrientationsOfFile> AnalyseOrientationsOutOfCore(const std::filesystem::path& input,
                                                        const std::optional<Eigen::Vector3d>& givenUp,
                                                        const JobControl& job = {});

}  // namespace lucent::pipelines
