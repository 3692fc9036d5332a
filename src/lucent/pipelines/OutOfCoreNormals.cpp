#include "lucent/pipelines/OutOfCoreNormals.h"

#include <algorithm>
#include <bit>
#include <functional>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>

#include <fmt/core.h>

#include "lucent/core/Random.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/LasWriter.h"
#include "lucent/io/PlyWriter.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/OutOfCorePasses.h"

namespace lucent::pipelines {
namespace {

// A slab point holds its position and id (20 bytes), its grid entry with the build's
// sort (34) and its normal and curvature in the slab's columns (16).
constexpr double kSlabPointBytes = 72;

std::uint64_t PerPointBytes(const index::NormalOptions& o) { return o.curvature ? 16 : 12; }

// On ranks a slab's normals travel to the ranks whose records hold their points: kept
// as 24-byte messages once the slab is estimated (with the slab's columns, within the
// 72 bytes a point above), then sent in rounds of at most kExchangePoints a rank, each
// copied about four times in flight (the messages, AllToAll's send, receive and
// by-source buffers): a fixed allowance.
struct SentNormal {
    std::uint64_t id;
    float n[3], curvature;
};
constexpr std::uint64_t kExchangePoints = std::uint64_t(1) << 16;
constexpr std::uint64_t kExchangeBytes = 4 * kExchangePoints * sizeof(SentNormal);
// Slabs a rank, where its memory allows more: a fraction of its points in memory at
// once, for a pass over the shared positions each.
constexpr std::uint64_t kSlabsPerRank = 4;

template <class T>
Result<void> Outcome(const Result<T>& r) {
    return r ? Result<void>() : Result<void>(Fail(r.error()));
}

// The output's block: the input's columns, then its normals (and curvature: replaced,
// and last, as EstimateNormals adds it).
void FillOutputBlock(const PointCloud& block, const float* nx, const float* ny, const float* nz, const float* curvature,
                     PointCloud& out) {
    out = block;
    const std::size_t n = block.Size();
    out.nx.assign(nx, nx + n), out.ny.assign(ny, ny + n), out.nz.assign(nz, nz + n);
    if (curvature) {
        std::erase_if(out.attributes, [](const Attribute& a) { return a.name == "curvature"; });
        out.attributes.emplace_back("curvature", ScalarType::Float32, n);
        std::copy_n(curvature, n, out.attributes.back().As<float>().begin());
    }
}

// The output's columns and origin, from the file's first block (for the header rank 0
// writes before any rank has its records' blocks).
Result<PointCloud> OutputLayout(const std::filesystem::path& input, bool curvature) {
    io::ReadOptions first;
    first.endRecord = 1;
    first.sixteenBitColour = false;  // the columns only: no scan of the colour depth
    PointCloud layout;
    auto read = io::StreamPointCloud(input, first, [&](const PointCloud& block, std::uint64_t) -> Result<void> {
        const std::vector<float> zeros(block.Size(), 0.f);
        FillOutputBlock(block, zeros.data(), zeros.data(), zeros.data(), curvature ? zeros.data() : nullptr, layout);
        return {};
    });
    if (!read) return Fail(read.error());
    return layout;
}

// The slabs on P ranks: about kSlabsPerRank a rank where that fits every rank's memory
// (the smallest cap that gives at most that many), else slabs of the smallest rank's
// budget.
Result<std::vector<std::pair<std::int64_t, std::int64_t>>> PlanSlabsOnRanks(const SlabGrid& grid, const Samples& s,
                                                                            const CloudSummary& c, std::int64_t halo,
                                                                            std::uint64_t maxSlabPoints, int P) {
    const std::uint64_t slabs = kSlabsPerRank * std::uint64_t(P);
    const std::uint64_t even = (c.points + slabs - 1) / slabs;
    for (int k = 0; k <= 16; ++k) {  // caps even x (1 + k / 8): room for the halos
        const std::uint64_t cap = even + even * std::uint64_t(k) / 8;
        if (cap > maxSlabPoints) break;
        auto planned = grid.Plan(s.histogram, c.bounds, halo, cap);
        if (planned && planned->size() <= slabs) return planned;
    }
    return grid.Plan(s.histogram, c.bounds, halo, maxSlabPoints);
}

}  // namespace

std::string NormalsOutOfCoreScope(std::span<const std::filesystem::path> inputs, const std::filesystem::path& output,
                                  const index::NormalOptions& o) {
    if (std::string input = OneStreamableInput(inputs); !input.empty()) return input;
    if (const std::string e = io::LowerExtension(output); e != ".ply" && e != ".las" && e != ".laz")
        return "a .ply, .las or .laz output";
    if (o.knn > 0) return "ball neighbourhoods (--radius or the default; not --knn)";
    return {};
}

Result<MemoryPlan> PlanNormalsMemory(std::span<const std::filesystem::path> inputs, const std::filesystem::path& output,
                                     const index::NormalOptions& options, std::uint64_t budget, bool force) {
    MemoryPlan plan;
    plan.budget = budget;
    plan.points = EstimatePointCount(inputs);
    plan.inCoreBytes = InCoreNormalsBytes(plan.points);
    plan.outOfCoreBytes = PerPointBytes(options) * plan.points + kOutOfCoreFixedBytes + kOutOfCoreMinimumWorkingBytes;
    return DecideMemoryPlan(plan, force, fmt::format("normals of {} points", plan.points),
                            NormalsOutOfCoreScope(inputs, output, options));
}

Result<OutOfCoreNormalsSummary> EstimateNormalsOutOfCore(const std::filesystem::path& input,
                                                         const std::filesystem::path& output,
                                                         const index::NormalOptions& options,
                                                         const MemoryPlan& plan, const JobControl& job,
                                                         const RankGroup* ranks) {
    if (const std::string scope = NormalsOutOfCoreScope({&input, 1}, output, options); !scope.empty())
        return Fail("out of core: takes " + scope + " today");
    // The records, counted (a text file's by its first pass, which the passes make anyway).
    const Result<std::uint64_t> counted = CountRecords({&input, 1}, job, ranks);  // agreed on ranks
    if (!counted) return Fail(counted.error());
    const std::uint64_t records = *counted;
    const bool split = SplitsAcrossRanks(records, ranks);
    if (split && io::LowerExtension(output) != ".ply")
        return Fail(fmt::format("{}: out of core on {} ranks writes a .ply output today", output.string(), ranks->Count()));
    if (ranks && ranks->Count() > 1 && !split)
        return Fail(fmt::format("{}: out of core on {} ranks needs at least {} points a rank", input.string(),
                                ranks->Count(), kRecordsPerRankToSplit));
    const OneRank alone;
    const RankGroup& group = split ? *ranks : alone;  // every collective call below is a no-op alone
    const int P = group.Count(), rank = group.Rank();
    const int threads = options.threads;
    using Clock = std::chrono::steady_clock;
    const auto secondsSince = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    auto stageStart = Clock::now();
    // The output: the input's records, about, plus 12 or 16 bytes a point (rank 0 makes it).
    std::error_code sizeError;
    const std::uint64_t inputBytes = std::filesystem::file_size(input, sizeError);
    LUCENT_TRY(group.Agree(rank == 0 ? io::CheckFreeSpace(output, (sizeError ? 0 : inputBytes) + PerPointBytes(options) * plan.points)
                                     : Result<void>()));
    // Ranks that read different files or were given different options would pair up
    // different collective steps below: refused.
    std::uint64_t alike = Mix64(plan.points ^ Mix64(std::bit_cast<std::uint64_t>(options.radius)));
    for (const std::uint64_t v : {std::uint64_t(options.maxNeighbours), std::uint64_t(options.curvature), options.seed,
                                  sizeError ? 0 : inputBytes})
        alike = Mix64(alike ^ v);
    const std::vector<std::uint64_t> each = GatherAllOf<std::uint64_t>(group, std::span(&alike, 1));
    if (std::adjacent_find(each.begin(), each.end(), std::not_equal_to<>()) != each.end())
        return Fail("the ranks read different clouds or chose different radii (do the inputs or options differ between ranks?)");

    InputPasses in(input, job);
    LUCENT_TRY(group.Agree(KeepPositionsWhereRoom(in, plan, job)));  // for the slabs' passes
    // The count and samples in one pass; the histogram comes with the radius sample's
    // pass, or with the samples when the radius is given (on ranks: a pass of its own).
    auto passed = split ? SummariseAndSampleOnRanks(in, records, false, group, plan.tempFolder)
                        : SummariseAndSample(in, records, false, options.radius != 0);
    if (!passed) return Fail(passed.error());  // agreed on ranks
    const CloudSummary& c = passed->first;
    Samples* samples = &passed->second;
    OutOfCoreNormalsSummary result;
    result.ranks = P;
    std::uint64_t dropped = in.Dropped();  // of this rank's records
    group.SumAll(std::span(&dropped, 1));
    result.droppedPoints = std::size_t(dropped);
    result.normals.points = std::size_t(c.points);
    if (c.points == 0) return Fail(input.string() + ": no points");
    if (split)
        job.Note(fmt::format("out of core on {} ranks: each counted and sampled about {} of the {} records{}", P,
                             records / std::uint64_t(P), records,
                             in.PositionsKept() ? ", then the positions were shared" : ""));

    // The radius and the grid's cell size as EstimateNormals chooses them (every rank alike).
    double radius = options.radius, cellSize = options.radius;
    if (radius == 0) {
        const double guess = index::GuessNeighbourDistanceFromSubsample(samples->guessSubsample, std::size_t(c.points),
                                                                        index::kDefaultRadiusNeighbour, threads);
        cellSize = 1.25 * guess;  // 1.25: EstimateNormals' margin
        auto r20 = DefaultRadiusOutOfCore(in, c, *samples, threads);
        LUCENT_TRY(group.Agree(Outcome(r20)));
        radius = *r20;
        if (radius > 0 && (radius > cellSize || radius < 0.5 * cellSize)) cellSize = radius;
        result.normals.defaultRadius = true;
    } else if (samples->histogram.empty()) {  // on ranks, drawn without the bounds
        samples->histogram.assign(kHistogramBins, 0);
        const int axis = LongestAxis(c.bounds);
        LUCENT_TRY(group.Agree(in.RunPositions("out of core: histogram", [&](const PointCloud& b, std::uint64_t) -> Result<void> {
            AddToHistogram(b, c.bounds, axis, samples->histogram);
            return {};
        })));
    }
    if (!(radius > 0)) return Fail(input.string() + ": out of core: no radius to estimate normals with");
    result.normals.radius = radius;
    result.normals.cellSize = cellSize;
    result.samplingSeconds = secondsSince(stageStart);

    // This rank's records' points: their ids [firstId, firstId + owned).
    const std::uint64_t firstId = split ? in.Split().idStarts[std::size_t(rank)] : 0;
    const std::uint64_t owned = split ? in.Split().idStarts[std::size_t(rank) + 1] - firstId : c.points;
    const std::uint64_t reserved = PerPointBytes(options) * owned + kOutOfCoreFixedBytes + (split ? kExchangeBytes : 0);
    const std::uint64_t working = plan.budget > reserved ? plan.budget - reserved : 0;
    std::uint64_t maxSlabPoints = std::max<std::uint64_t>(1, std::uint64_t(double(working) / kSlabPointBytes));
    if (split) {  // every rank plans the same slabs: the smallest budget's
        const std::vector<std::uint64_t> caps = GatherAllOf<std::uint64_t>(group, std::span(&maxSlabPoints, 1));
        maxSlabPoints = *std::min_element(caps.begin(), caps.end());
    }
    const int axis = LongestAxis(c.bounds);
    const SlabGrid slabGrid(c.bounds, axis, cellSize);
    // The kernel reads the cells within ceil(radius / cell) of a point's cell.
    const std::int64_t halo = std::max<std::int64_t>(1, std::int64_t(std::ceil(radius / cellSize - 1e-9)));
    auto slabs = split ? PlanSlabsOnRanks(slabGrid, *samples, c, halo, maxSlabPoints, P)
                       : slabGrid.Plan(samples->histogram, c.bounds, halo, maxSlabPoints);
    if (!slabs)
        return Fail(fmt::format("out of core: normals: {} (--memory {}); give more memory", slabs.error(), FormatBytes(plan.budget)));
    result.slabs = int(slabs->size());

    const std::size_t mine = static_cast<std::size_t>(owned);
    std::vector<float> nx(mine), ny(mine), nz(mine);
    std::vector<float> curvature(options.curvature ? mine : 0);
    const auto store = [&](std::uint64_t id, const float* n, float curv) {
        const std::size_t at = std::size_t(id - firstId);
        nx[at] = n[0], ny[at] = n[1], nz[at] = n[2];
        if (options.curvature) curvature[at] = curv;
    };
    const std::vector<std::uint64_t>& idStarts = in.Split().idStarts;
    std::uint64_t zeroNormals = 0;
    // Slab t is rank t mod P's; in round k each rank estimates its k-th slab, then the
    // normals go to their records' ranks (one process: straight into place).
    const std::size_t rounds = (slabs->size() + std::size_t(P) - 1) / std::size_t(P);
    for (std::size_t round = 0; round < rounds; ++round) {
        std::vector<std::vector<SentNormal>> toRank(static_cast<std::size_t>(P));
        const auto estimateMine = [&]() -> Result<void> {
            const std::size_t t = round * std::size_t(P) + std::size_t(rank);
            if (t >= slabs->size()) return {};
            const auto [c0, c1] = (*slabs)[t];
            stageStart = Clock::now();
            auto slab = LoadSlab(in, slabGrid, c0 - halo, c1 + halo, fmt::format("out of core: normals, slab {}", t + 1),
                                 slabGrid.PointsIn(samples->histogram, c.bounds, c0 - halo, c1 + halo));
            if (!slab) return Fail(slab.error());
            result.loadingSeconds += secondsSince(stageStart);
            if (slab->points.Empty()) return {};
            stageStart = Clock::now();
            index::NormalOptions o = options;
            o.radius = radius, o.cellSize = cellSize, o.gridFrame = &c.bounds;
            auto estimated = index::EstimateNormals(slab->points, o, {});
            if (!estimated) return Fail(input.string() + ": " + estimated.error());
            const PointCloud& p = slab->points;
            const std::vector<float>& along = axis == 0 ? p.x : axis == 1 ? p.y : p.z;
            const float* curv = options.curvature ? p.FindAttribute("curvature")->As<float>().data() : nullptr;
            for (std::size_t i = 0; i < p.Size(); ++i) {
                const std::int64_t k = slabGrid.CellOf(along[i]);
                if (k < c0 || k >= c1) continue;  // a halo point: its own slab estimates it
                const SentNormal n{slab->ids[i], {p.nx[i], p.ny[i], p.nz[i]}, curv ? curv[i] : 0.f};
                zeroNormals += n.n[0] == 0.f && n.n[1] == 0.f && n.n[2] == 0.f;
                if (!split) {
                    store(n.id, n.n, n.curvature);
                    continue;
                }
                const auto owner = std::upper_bound(idStarts.begin(), idStarts.end(), n.id) - idStarts.begin() - 1;
                toRank[std::size_t(owner)].push_back(n);
            }
            in.SampleMemory();
            result.estimatingSeconds += secondsSince(stageStart);
            return {};
        };
        LUCENT_TRY(group.Agree(estimateMine()));
        if (!split) continue;
        // The messages in rounds of at most kExchangePoints a rank (as many as the
        // fullest rank needs), each destination's list cut into that many pieces.
        std::uint64_t most = 0;
        for (const std::vector<SentNormal>& to : toRank) most = std::max<std::uint64_t>(most, to.size());
        const std::vector<std::uint64_t> mostOf = GatherAllOf<std::uint64_t>(group, std::span(&most, 1));
        const std::uint64_t pieces = std::max<std::uint64_t>(
            1, (*std::max_element(mostOf.begin(), mostOf.end()) + kExchangePoints - 1) / kExchangePoints);
        for (std::uint64_t piece = 0; piece < pieces; ++piece) {
            std::vector<std::vector<std::byte>> bytes(static_cast<std::size_t>(P));
            for (std::size_t d = 0; d < bytes.size(); ++d) {
                const std::size_t n = toRank[d].size();
                const std::size_t b = std::size_t(n * piece / pieces), e = std::size_t(n * (piece + 1) / pieces);
                const auto part = std::as_bytes(std::span(toRank[d]).subspan(b, e - b));
                bytes[d].assign(part.begin(), part.end());
            }
            for (const std::vector<std::byte>& from : group.AllToAll(bytes)) {
                for (std::size_t at = 0; at + sizeof(SentNormal) <= from.size(); at += sizeof(SentNormal)) {
                    SentNormal n;
                    std::memcpy(&n, from.data() + at, sizeof n);
                    store(n.id, n.n, n.curvature);
                }
            }
            in.SampleMemory();
        }
    }
    group.SumAll(std::span(&zeroNormals, 1));
    result.normals.zeroNormals = std::size_t(zeroNormals);
    in.DropPositions();
    stageStart = Clock::now();

    // The input once more (this rank's records), written with its normals, in its order:
    // alone through the stream writer; on ranks each at its records' offset in rank 0's file.
    const std::string stage = "out of core: writing " + output.filename().string();
    PointCloud out;
    const auto fill = [&](const PointCloud& block, std::uint64_t id) {
        const std::size_t at = std::size_t(id - firstId);
        FillOutputBlock(block, nx.data() + at, ny.data() + at, nz.data() + at,
                        options.curvature ? curvature.data() + at : nullptr, out);
    };
    if (!split) {
        // A LAS header needs the whole cloud's bounds first: those of the count pass.
        const std::string extension = io::LowerExtension(output);
        std::optional<io::PlyStreamWriter> ply;
        std::optional<io::LasStreamWriter> las;
        LUCENT_TRY(in.Run(stage, [&](const PointCloud& block, std::uint64_t id) -> Result<void> {
            fill(block, id);
            if (extension == ".ply") {
                if (!ply) {
                    auto created = io::PlyStreamWriter::Create(out, c.points, output);
                    if (!created) return Fail(created.error());
                    ply.emplace(std::move(*created));
                }
                return ply->Append(out);
            }
            if (!las) {
                auto created = io::LasStreamWriter::Create(out, c.points, c.bounds, output, extension == ".laz");
                if (!created) return Fail(created.error());
                las.emplace(std::move(*created));
            }
            return las->Append(out);
        }));
        LUCENT_TRY(ply ? ply->Commit() : las->Finish());
    } else {
        auto layout = OutputLayout(input, options.curvature);
        LUCENT_TRY(group.Agree(Outcome(layout)));
        std::optional<io::PlyStreamWriter> writer;  // rank 0's: the header and the commit
        std::string temporary;
        const auto create = [&]() -> Result<void> {
            auto created = io::PlyStreamWriter::Create(*layout, c.points, output);
            if (!created) return Fail(created.error());
            writer.emplace(std::move(*created));
            auto path = writer->OpenForParts();
            if (!path) return Fail(path.error());
            temporary = path->string();
            return {};
        };
        LUCENT_TRY(group.Agree(rank == 0 ? create() : Result<void>()));
        std::uint64_t length = temporary.size();
        group.Broadcast(std::as_writable_bytes(std::span(&length, 1)), 0);
        temporary.resize(std::size_t(length));
        group.Broadcast(std::as_writable_bytes(std::span(temporary.data(), temporary.size())), 0);
        std::optional<io::PlyPartWriter> part;
        const auto writeMine = [&]() -> Result<void> {
            auto opened = io::PlyPartWriter::Open(temporary, *layout, c.points, output.string());
            if (!opened) return Fail(opened.error());
            part.emplace(std::move(*opened));
            in.ReadRecords(in.Split().first, in.Split().end, firstId);
            return in.Run(stage, [&](const PointCloud& block, std::uint64_t id) -> Result<void> {
                fill(block, id);
                return part->WriteAt(id, out);
            });
        };
        LUCENT_TRY(group.Agree(writeMine()));
        std::uint64_t written = part->Written();
        group.SumAll(std::span(&written, 1));
        part.reset();
        LUCENT_TRY(group.Agree(rank == 0 ? writer->CommitParts(written) : Result<void>()));
    }
    result.writingSeconds = secondsSince(stageStart);
    result.passes = in.Count();
    const std::uint64_t peak = in.PeakAnonymous();
    const std::vector<std::uint64_t> peaks = GatherAllOf<std::uint64_t>(group, std::span(&peak, 1));
    result.peakAnonymousBytes = *std::max_element(peaks.begin(), peaks.end());
    return result;
}

}  // namespace lucent::pipelines
