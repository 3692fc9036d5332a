// lucent planes: what a scan is made of, from its normals: the dominant surface
// directions (floors, wall families, roof slopes), the parallel planes along each, and
// the up direction chosen and why. Text for people, --json (fixed keys) for scripts.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "CliSupport.h"
#include "Commands.h"
#include "lucent/analysis/UpDirection.h"
#include "lucent/index/NormalEstimation.h"
#include "lucent/pipelines/MemoryBudget.h"
#include "lucent/pipelines/OutOfCorePasses.h"
#include "lucent/pipelines/Scene.h"
#include "lucent/pipelines/SceneAnalysis.h"

namespace lucent::cli {
namespace {

struct PlanesArgs {
    std::vector<std::string> inputs;
    std::string up;
    bool json = false;
    int threads = 0;
    bool quiet = false;
    bool strict = false;
    std::string memory;  // --memory SIZE; empty: what the machine has available
    bool outOfCore = false;
};

std::string PlaneLine(const analysis::Plane& p) {
    return fmt::format("    at {:>10.3f}  {:5.1f}%   x {:.2f}..{:.2f}  y {:.2f}..{:.2f}  z {:.2f}..{:.2f}", p.offset,
                       100 * p.fraction, p.extentMin.x(), p.extentMax.x(), p.extentMin.y(), p.extentMax.y(),
                       p.extentMin.z(), p.extentMax.z());
}

int RunPlanes(const PlanesArgs& args) {
    std::optional<Eigen::Vector3d> givenUp;
    if (!args.up.empty() && args.up != "auto") {
        auto up = ParseVec3(args.up, "--up");
        if (!up) return ReportError(up.error());
        if (!(up->norm() > 0)) return ReportError("--up: must be a non-zero direction");
        givenUp = up->normalized();
    }
    io::ReadOptions readOptions;
    readOptions.warn = Warn;
    readOptions.progress = TerminalProgress(args.quiet);
    readOptions.strict = args.strict;
    // Planes look at positions and normals only (a layered LAZ read skips every other layer).
    readOptions.fields = io::PointFields::None();
    readOptions.fields.normals = true;
    const std::vector<std::filesystem::path> inputs(args.inputs.begin(), args.inputs.end());
    pipelines::JobControl job;
    job.warn = Warn;
    job.progress = readOptions.progress;
    // In core or out of core (from the surface sample alone, drawn in passes over a file
    // with normals), decided before anything large is read.
    auto budgetOrError = MemoryBudget(args.memory);
    if (!budgetOrError) return ReportError(budgetOrError.error());
    const std::uint64_t budget = *budgetOrError;
    pipelines::MemoryPlan estimate;
    estimate.budget = budget;
    estimate.points = pipelines::EstimatePointCount(inputs);
    estimate.inCoreBytes = pipelines::InCoreNormalsBytes(estimate.points);  // the columns, and normals if estimated
    estimate.outOfCoreBytes = pipelines::kOutOfCoreFixedBytes + pipelines::kOutOfCoreMinimumWorkingBytes;  // a sample
    auto plan = pipelines::DecideMemoryPlan(estimate, args.outOfCore, fmt::format("{} points", estimate.points),
                                            pipelines::OneStreamableInput(inputs));
    if (!plan) return ReportError(plan.error());
    std::optional<pipelines::SceneAnalysis> analysed;
    std::size_t cloudPoints = 0;
    if (plan->outOfCore) {
        auto file = pipelines::AnalyseOrientationsOutOfCore(inputs.front(), givenUp, job);
        if (!file) return ReportError(file.error());
        if (file->droppedPoints) Warn(fmt::format("dropped {} points with NaN or infinite coordinates", file->droppedPoints));
        analysed.emplace();
        analysed->orientations = std::move(file->orientations);
        cloudPoints = std::size_t(file->points);
    } else {
        auto scene = pipelines::LoadScene(inputs, readOptions);
        if (!scene) return ReportError(scene.error());
        PointCloud& cloud = scene->cloud;
        const std::size_t dropped = index::DropNonFinitePoints(cloud);
        if (dropped) Warn(fmt::format("dropped {} points with NaN or infinite coordinates", dropped));
        auto inMemory = pipelines::AnalyseScene(cloud, givenUp, args.threads, job);
        if (!inMemory) return ReportError(args.inputs.front() + ": " + inMemory.error());
        analysed = std::move(*inMemory);
        cloudPoints = cloud.Size();
    }
    const analysis::SceneOrientations& o = analysed->orientations;

    if (args.json) {
        fmt::print("{}\n", pipelines::OrientationsJson(o));
        return 0;
    }
    fmt::print("{}: {} points, {} sampled with normals (area-weighted); directions within {:g} degrees\n",
               args.inputs.size() == 1 ? args.inputs.front() : fmt::format("{} inputs", args.inputs.size()),
               cloudPoints, o.samplePoints, o.angleDegrees);
    fmt::print("up {} ({}{})\n", analysis::FormatDirection(o.up), givenUp ? "given with --up" : "auto: " + o.upReason,
               givenUp ? "" : "; --up to override");
    for (std::size_t k = 0; k < o.directions.size(); ++k) {
        const auto& d = o.directions[k];
        fmt::print("dir:{}  {:<10}  normal {:>7.4f},{:>7.4f},{:>7.4f}  {:5.1f}% of the surface, {} plane{}\n", k,
                   analysis::Name(d.kind), d.normal.x(), d.normal.y(), d.normal.z(), 100 * d.fraction, d.planes.size(),
                   d.planes.size() == 1 ? "" : "s");
        for (const auto& p : d.planes) fmt::print("{}\n", PlaneLine(p));
    }
    if (o.directions.empty()) fmt::print("no dominant direction: no surface orientation holds 3% of the surface\n");
    fmt::print("time: normals {:.2f} s{}, orientations {:.3f} s\n", analysed->secondsNormals,
               analysed->estimatedNormals ? " (estimated)" : " (from the file)", analysed->secondsAnalysis);
    return 0;
}

}  // namespace

void AddPlanesCommand(CLI::App& app, Action& action) {
    auto args = std::make_shared<PlanesArgs>();
    CLI::App* cmd = app.add_subcommand(
        "planes", "Dominant surface directions and planes (floors, walls, roof slopes) and the up direction");
    cmd->add_option("inputs", args->inputs, "Point cloud files, read as one scene")->required();
    cmd->add_flag("--json", args->json, "Print JSON: up, up_reason, directions [{normal, fraction, kind, planes "
                                        "[{offset, fraction, extent_min, extent_max}]}]");
    cmd->add_option("--up", args->up, "Up direction x,y,z (default: auto, decided from the data)");
    cmd->add_option("--threads", args->threads, "Threads for the normal estimation (0: all)");
    cmd->add_flag("--strict", args->strict, kStrictHelp);
    cmd->add_option("--memory", args->memory,
                    "Memory it may use (e.g. 8G; default: what the machine has available). Above it a file with "
                    "normals is analysed out of core, from its surface sample, with the same result");
    cmd->add_flag("--out-of-core", args->outOfCore, "Analyse out of core whatever the memory estimate (same result)");
    cmd->add_flag("-q,--quiet", args->quiet, "No progress bar");
    cmd->callback([args, &action] { action = [args] { return RunPlanes(*args); }; });
}

}  // namespace lucent::cli
