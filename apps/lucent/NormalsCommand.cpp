// lucent normals: paper Step 1 as a command. Reads one or more clouds (as one scene),
// drops points with NaN/Inf coordinates, estimates a PCA normal per point and writes
// every input column plus nx, ny, nz (and curvature) as binary PLY, or as LAS/LAZ with
// the normals (and curvature) in float32 extra bytes.
//
// The progress bar goes to stderr; the summary (what was chosen and counted, and the
// time of each step) goes to stdout, since the result itself goes to a file.
#include <bit>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "lucent/io/FilePaths.h"
#include "Commands.h"
#include "Ranks.h"
#include "lucent/core/Random.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/OutOfCoreNormals.h"
#include "lucent/pipelines/OutOfCorePasses.h"

namespace lucent::cli {
namespace {

struct NormalsArgs {
    CLI::Option* radiusOption = nullptr;
    CLI::Option* knnOption = nullptr;
    CLI::Option* maxNeighboursOption = nullptr;
    std::vector<std::string> inputs;
    std::string output;
    double radius = 0;
    int knn = 0;
    int maxNeighbours = 0;
    bool curvature = false;
    int threads = 0;
    std::uint64_t seed = index::kDefaultNormalSeed;
    bool quiet = false;
    bool strict = false;
    std::string memory;  // --memory SIZE; empty: what the machine has available
    std::filesystem::path temp;  // --temp DIR; empty: beside the output
    bool outOfCore = false;
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Result<void> CheckArgs(const NormalsArgs& args) {
    const bool radiusGiven = args.radiusOption->count() > 0, knnGiven = args.knnOption->count() > 0;
    if (radiusGiven && !(args.radius > 0) )
        return Fail(fmt::format("--radius: must be a positive length, got {}", args.radius));
    if (knnGiven && args.knn <= 0) return Fail(fmt::format("--knn: must be a positive number of points, got {}", args.knn));
    if (radiusGiven && knnGiven) return Fail("--radius and --knn exclude each other");
    if (args.maxNeighbours < 0) return Fail(fmt::format("--max-nn: must be 0 (no cap) or positive, got {}", args.maxNeighbours));
    if (knnGiven && args.maxNeighboursOption->count() > 0) return Fail("--max-nn caps a radius neighbourhood; it does not apply to --knn");
    if (args.threads < 0) return Fail(fmt::format("--threads: must be 0 (all) or positive, got {}", args.threads));
    return {};
}

std::string Neighbourhood(const index::NormalSummary& s, int maxNeighbours) {
    std::string neighbourhood;
    if (s.knn > 0) neighbourhood = fmt::format("{} nearest points", s.knn);
    else
        neighbourhood = fmt::format("radius {:.6g}{}", s.radius,
                                    s.defaultRadius ? " (default: median distance to the 20th nearest neighbour)" : "");
    if (s.knn == 0 && maxNeighbours > 0) neighbourhood += fmt::format(", at most {} points", maxNeighbours);
    return neighbourhood;
}

// " on P ranks (T threads each)" under mpirun, else nothing.
std::string OnRanks(int threads) {
    const Ranks& ranks = ThisProcess();
    if (!ranks.mpi) return {};
    return fmt::format(" on {} rank{} ({} thread{} each)", ranks.count, ranks.count == 1 ? "" : "s", threads,
                       threads == 1 ? "" : "s");
}

// Whether ranks split the input's records (a text file's counted by its first pass, which
// the passes reuse; one that cannot be read fails in them).
bool SplitsOnRanks(std::span<const std::filesystem::path> inputs) {
    const auto records = pipelines::CountRecords(inputs);
    return records && pipelines::SplitsAcrossRanks(*records, &WorldRanks());
}

// One process out of core, or (onRanks) the ranks splitting the file between them.
int RunOutOfCore(const NormalsArgs& args, const index::NormalOptions& options, const pipelines::MemoryPlan& plan,
                 const ProgressFn& progress, std::chrono::steady_clock::time_point start, bool onRanks) {
    pipelines::JobControl job;
    job.progress = progress;
    job.warn = Warn;
    if (!args.quiet) {
        job.note = Note;
        Note(pipelines::Describe(plan) +
             (onRanks ? "; the ranks split the file, each holding its slabs and its records' normals" : ""));
    }
    auto done = pipelines::EstimateNormalsOutOfCore(args.inputs.front(), args.output, options, plan, job,
                                                    onRanks ? &WorldRanks() : nullptr);
    if (!done) return ReportError(done.error());  // every rank fails alike
    if (!ThisProcess().Root()) return 0;
    const index::NormalSummary& s = done->normals;
    fmt::print("{}: {} points, {} (out of core: {} slabs, {} passes over the input{}, peak anonymous memory {}{})\n",
               args.output, s.points, Neighbourhood(s, args.maxNeighbours), done->slabs, done->passes,
               onRanks ? " by each rank" : "", pipelines::FormatBytes(done->peakAnonymousBytes),
               onRanks ? " on the largest rank" : "");
    fmt::print("zero normals: {} (fewer than 3 neighbours or all coincident); dropped {} points with NaN/Inf coordinates\n",
               s.zeroNormals, done->droppedPoints);
    fmt::print("time: count, samples and radius {:.2f} s, slabs loaded {:.2f} s, estimated {:.2f} s, write {:.2f} s, "
               "total {:.2f} s{}\n",
               done->samplingSeconds, done->loadingSeconds, done->estimatingSeconds, done->writingSeconds,
               SecondsSince(start), OnRanks(options.threads));
    return 0;
}

// Under mpirun (Ranks.h) every rank reads the cloud and builds the neighbour index, and
// computes the normals of its contiguous range of points (NormalOptions::pointsBegin:
// each as the whole pass gives it); rank 0 gathers the columns and writes the file.
std::vector<std::size_t> RangeBegins(std::size_t points, int ranks) {
    std::vector<std::size_t> begins(std::size_t(ranks) + 1);
    const std::size_t p = std::size_t(ranks), base = points / p, extra = points % p;
    for (std::size_t r = 0; r <= p; ++r) begins[r] = base * r + extra * r / p;  // points * r / p, without overflow
    return begins;
}

// Rank 0 receives every rank's range of the normal (and curvature) columns and the
// summary's counts summed.
void GatherNormals(PointCloud& cloud, index::NormalSummary& summary) {
    const Ranks& ranks = ThisProcess();
    const std::vector<std::size_t> begins = RangeBegins(cloud.Size(), ranks.count);
    GatherToRoot(cloud.nx, begins), GatherToRoot(cloud.ny, begins), GatherToRoot(cloud.nz, begins);
    if (Attribute* curvature = cloud.FindAttribute("curvature")) GatherToRoot(curvature->As<float>(), begins);
    summary.zeroNormals = std::size_t(SumToRoot(std::uint64_t(summary.zeroNormals)));
    summary.neighbours = SumToRoot(summary.neighbours);
    summary.rangePoints = std::size_t(SumToRoot(std::uint64_t(summary.rangePoints)));
    summary.meanNeighbours = summary.rangePoints ? double(summary.neighbours) / double(summary.rangePoints) : 0.0;
}

int RunNormals(const NormalsArgs& args) {
    const auto start = std::chrono::steady_clock::now();
    if (auto valid = CheckArgs(args); !valid) return ReportError(valid.error());
    const std::filesystem::path output(args.output);
    const std::vector<std::filesystem::path> inputs(args.inputs.begin(), args.inputs.end());
    if (auto same = Agree(io::CheckNotAnInput(output, inputs)); !same) return ReportError(same.error());
    const Ranks& ranks = ThisProcess();

    const ProgressFn progress = TerminalProgress(args.quiet);
    index::NormalOptions options;
    options.radius = args.radius;
    options.knn = args.knn;
    options.maxNeighbours = args.maxNeighbours;
    options.curvature = args.curvature;
    options.threads = args.threads == 0 && ranks.mpi ? ThreadsPerRank() : args.threads;
    options.seed = args.seed;
    // In core or out of core, decided before anything large is read. Ranks on one node
    // share its memory.
    auto budgetOrError = MemoryBudget(args.memory, ranks.onNode);
    if (!budgetOrError) return ReportError(budgetOrError.error());
    const std::uint64_t budget = *budgetOrError;
    auto plan = pipelines::PlanNormalsMemory(inputs, output, options, budget, args.outOfCore);
    if (plan) plan->tempFolder = TemporaryFolder(args.temp, output);
    // Two or more ranks split one streamable file between them (each holds only its
    // slabs); other jobs hold the whole cloud on every rank.
    const bool streamed = plan && ranks.count > 1 && pipelines::NormalsOutOfCoreScope(inputs, output, options).empty() &&
                          io::LowerExtension(output) == ".ply" && SplitsOnRanks(inputs);
    Result<void> planned = !plan ? Result<void>(Fail(plan.error()))
                           : streamed || ranks.count == 1
                               ? Result<void>()
                               : PlanFitsRanks(plan->outOfCore, pipelines::Describe(*plan),
                                               fmt::format("ranks split one PLY, LAS, LAZ or text file of at least {} points a "
                                                           "rank, written as .ply, with a ball neighbourhood",
                                                           pipelines::kRecordsPerRankToSplit));
    if (auto ok = Agree(planned); !ok) return ReportError(ok.error());
    // Every rank on the same path (a rank whose file differs might choose another).
    if (auto same = AgreeOnFingerprint(streamed ? 1 : 2, true, "the ranks read different clouds or chose different radii"); !same)
        return ReportError(same.error());
    if (plan->outOfCore || streamed) return RunOutOfCore(args, options, *plan, progress, start, streamed);

    io::ReadOptions readOptions;
    readOptions.warn = Warn;
    readOptions.progress = progress;
    readOptions.strict = args.strict;
    std::vector<std::filesystem::path> paths(args.inputs.begin(), args.inputs.end());
    auto cloud = io::ReadPointClouds(paths, readOptions);
    if (auto read = Agree(cloud); !read) return ReportError(read.error());
    const double readSeconds = SecondsSince(start);

    const std::size_t dropped = index::DropNonFinitePoints(*cloud);
    if (ranks.mpi) {
        const std::vector<std::size_t> begins = RangeBegins(cloud->Size(), ranks.count);
        options.pointsBegin = begins[std::size_t(ranks.rank)], options.pointsEnd = begins[std::size_t(ranks.rank) + 1];
    }
    const auto normalsStart = std::chrono::steady_clock::now();
    auto summary = index::EstimateNormals(*cloud, options, progress);
    if (!summary) summary = Fail(args.inputs.front() + ": " + summary.error());
    if (auto estimated = Agree(summary); !estimated) return ReportError(estimated.error());
    const std::uint64_t fingerprint = Mix64(cloud->Size() ^ Mix64(std::bit_cast<std::uint64_t>(summary->radius)));
    if (auto same = AgreeOnFingerprint(fingerprint, true, "the ranks read different clouds or chose different radii"); !same)
        return ReportError(same.error());
    if (ranks.mpi) GatherNormals(*cloud, *summary);
    const double normalsSeconds = SecondsSince(normalsStart);

    const auto writeStart = std::chrono::steady_clock::now();
    io::WriteOptions writeOptions;
    writeOptions.progress = progress;
    if (auto written = Agree(ranks.Root() ? io::WritePointCloud(*cloud, output, writeOptions) : Result<void>()); !written)
        return ReportError(written.error());
    const double writeSeconds = SecondsSince(writeStart);
    if (!ranks.Root()) return 0;

    const index::NormalSummary& s = *summary;
    fmt::print("{}: {} points, {}, {:.1f} neighbours on average\n", output.string(), s.points,
               Neighbourhood(s, args.maxNeighbours), s.meanNeighbours);
    fmt::print("zero normals: {} (fewer than 3 neighbours or all coincident); dropped {} points with NaN/Inf coordinates\n",
               s.zeroNormals, dropped);
    fmt::print("time: read {:.2f} s, normals {:.2f} s, write {:.2f} s, total {:.2f} s{}\n", readSeconds, normalsSeconds,
               writeSeconds, SecondsSince(start), OnRanks(options.threads));
    return 0;
}

}  // namespace

void AddNormalsCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<NormalsArgs>();
    CLI::App* cmd = app.add_subcommand("normals", "Estimate a PCA normal per point (paper Step 1) and write binary PLY");
    cmd->add_option("inputs", args->inputs, "Point cloud files, read as one scene")->required();
    cmd->add_option("-o,--output", args->output, "Output .ply (every input column plus nx, ny, nz), or .las/.laz (LAS fields plus nx, ny, nz as extra bytes)")->required();
    args->radiusOption = cmd->add_option(
        "--radius", args->radius, "Ball radius in the cloud's units (default: median distance to the 20th nearest neighbour)");
    args->knnOption = cmd->add_option("--knn", args->knn, "Use the K nearest points (the point included) instead of a ball");
    args->maxNeighboursOption =
        cmd->add_option("--max-nn", args->maxNeighbours, "Keep at most the M nearest points of the ball (0: no cap)");
    cmd->add_flag("--curvature", args->curvature, "Add property 'curvature' = l0 / (l0 + l1 + l2)");
    cmd->add_option("--threads", args->threads, "Worker threads (0: all cores); the result is the same for any");
    cmd->add_option("--seed", args->seed, "Seed of the sample that picks the default radius");
    cmd->add_flag("--strict", args->strict, kStrictHelp);
    cmd->add_option("--memory", args->memory,
                    "Memory the estimate may use (e.g. 8G; default: what the machine has available). Above it the "
                    "normals are estimated out of core, slab by slab, with the same output file");
    cmd->add_option("--temp", args->temp,
                    "Folder for out-of-core temporary files (the positions, 12 bytes a point; default: beside the "
                    "output). They have no name and go away when the job ends, however it ends")
        ->check(CLI::ExistingDirectory);
    cmd->add_flag("--out-of-core", args->outOfCore, "Estimate out of core whatever the memory estimate (same output)");
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar");
    cmd->callback([args, &action] { action = [args] { return RunNormals(*args); }; });
}

}  // namespace lucent::cli
