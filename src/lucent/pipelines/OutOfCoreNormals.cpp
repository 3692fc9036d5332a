#include "lucent/pipelines/OutOfCoreNormals.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <fmt/core.h>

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

std::string OutOfScope(std::span<const std::filesystem::path> inputs, const std::filesystem::path& output,
                       const index::NormalOptions& o) {
    if (std::string input = OneStreamableInput(inputs); !input.empty()) return input;
    if (const std::string e = io::LowerExtension(output); e != ".ply" && e != ".las" && e != ".laz")
        return "a .ply, .las or .laz output";
    if (o.knn > 0) return "ball neighbourhoods (--radius or the default; not --knn)";
    return {};
}

}  // namespace

Result<MemoryPlan> PlanNormalsMemory(std::span<const std::filesystem::path> inputs, const std::filesystem::path& output,
                                     const index::NormalOptions& options, std::uint64_t budget, bool force) {
    MemoryPlan plan;
    plan.budget = budget;
    plan.points = EstimatePointCount(inputs);
    plan.inCoreBytes = InCoreNormalsBytes(plan.points);
    plan.outOfCoreBytes = PerPointBytes(options) * plan.points + kOutOfCoreFixedBytes + kOutOfCoreMinimumWorkingBytes;
    return DecideMemoryPlan(plan, force, fmt::format("normals of {} points", plan.points),
                            OutOfScope(inputs, output, options));
}

Result<OutOfCoreNormalsSummary> EstimateNormalsOutOfCore(const std::filesystem::path& input,
                                                         const std::filesystem::path& output,
                                                         const index::NormalOptions& options,
                                                         const MemoryPlan& plan, const JobControl& job) {
    if (const std::string scope = OutOfScope({&input, 1}, output, options); !scope.empty())
        return Fail("out of core: takes " + scope + " today");
    const int threads = options.threads;
    using Clock = std::chrono::steady_clock;
    const auto secondsSince = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
    auto stageStart = Clock::now();
    // The output: the input's records, about, plus 12 or 16 bytes a point.
    std::error_code sizeError;
    const std::uint64_t inputBytes = std::filesystem::file_size(input, sizeError);
    LUCENT_TRY(io::CheckFreeSpace(output, (sizeError ? 0 : inputBytes) + PerPointBytes(options) * plan.points));
    InputPasses in(input, job);
    LUCENT_TRY(KeepPositionsWhereRoom(in, plan, job));  // for the slabs' passes
    // The count and samples in one pass; the histogram comes with the radius sample's
    // pass, or with the samples when the radius is given.
    auto passed = SummariseAndSample(in, plan.points, false, options.radius != 0);
    if (!passed) return Fail(passed.error());
    const CloudSummary& c = passed->first;
    Samples* samples = &passed->second;
    OutOfCoreNormalsSummary result;
    result.droppedPoints = std::size_t(in.Dropped());
    result.normals.points = std::size_t(c.points);
    if (c.points == 0) return Fail(input.string() + ": no points");

    // The radius and the grid's cell size as EstimateNormals chooses them.
    double radius = options.radius, cellSize = options.radius;
    if (radius == 0) {
        const double guess = index::GuessNeighbourDistanceFromSubsample(samples->guessSubsample, std::size_t(c.points),
                                                                        index::kDefaultRadiusNeighbour, threads);
        cellSize = 1.25 * guess;  // 1.25: EstimateNormals' margin
        auto r20 = DefaultRadiusOutOfCore(in, c, *samples, threads);
        if (!r20) return Fail(r20.error());
        radius = *r20;
        if (radius > 0 && (radius > cellSize || radius < 0.5 * cellSize)) cellSize = radius;
        result.normals.defaultRadius = true;
    }
    if (!(radius > 0)) return Fail(input.string() + ": out of core: no radius to estimate normals with");
    result.normals.radius = radius;
    result.normals.cellSize = cellSize;
    result.samplingSeconds = secondsSince(stageStart);

    const std::uint64_t reserved = PerPointBytes(options) * c.points + kOutOfCoreFixedBytes;
    const std::uint64_t working = plan.budget > reserved ? plan.budget - reserved : 0;
    const std::uint64_t maxSlabPoints = std::max<std::uint64_t>(1, std::uint64_t(double(working) / kSlabPointBytes));
    const int axis = LongestAxis(c.bounds);
    const SlabGrid slabGrid(c.bounds, axis, cellSize);
    // The kernel reads the cells within ceil(radius / cell) of a point's cell.
    const std::int64_t halo = std::max<std::int64_t>(1, std::int64_t(std::ceil(radius / cellSize - 1e-9)));
    auto slabs = slabGrid.Plan(samples->histogram, c.bounds, halo, maxSlabPoints);
    if (!slabs)
        return Fail(fmt::format("out of core: normals: {} (--memory {}); give more memory", slabs.error(), FormatBytes(plan.budget)));

    std::vector<float> nx(std::size_t(c.points)), ny(std::size_t(c.points)), nz(std::size_t(c.points));
    std::vector<float> curvature(options.curvature ? std::size_t(c.points) : 0);
    for (const auto& [c0, c1] : *slabs) {
        ++result.slabs;
        stageStart = Clock::now();
        auto slab = LoadSlab(in, slabGrid, c0 - halo, c1 + halo, fmt::format("out of core: normals, slab {}", result.slabs),
                             slabGrid.PointsIn(samples->histogram, c.bounds, c0 - halo, c1 + halo));
        if (!slab) return Fail(slab.error());
        result.loadingSeconds += secondsSince(stageStart);
        if (slab->points.Empty()) continue;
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
            const std::size_t id = std::size_t(slab->ids[i]);
            nx[id] = p.nx[i], ny[id] = p.ny[i], nz[id] = p.nz[i];
            if (curv) curvature[id] = curv[i];
            result.normals.zeroNormals += p.nx[i] == 0.f && p.ny[i] == 0.f && p.nz[i] == 0.f;
        }
        result.estimatingSeconds += secondsSince(stageStart);
    }
    stageStart = Clock::now();

    // The input once more, written with its normals, in its order. A LAS header needs the
    // whole cloud's bounds first: those of the count pass.
    const std::string extension = io::LowerExtension(output);
    std::optional<io::PlyStreamWriter> ply;
    std::optional<io::LasStreamWriter> las;
    PointCloud out;
    LUCENT_TRY(in.Run("out of core: writing " + output.filename().string(),
                      [&](const PointCloud& block, std::uint64_t firstId) -> Result<void> {
                          out = block;
                          const std::size_t n = block.Size();
                          out.nx.assign(nx.begin() + std::ptrdiff_t(firstId), nx.begin() + std::ptrdiff_t(firstId + n));
                          out.ny.assign(ny.begin() + std::ptrdiff_t(firstId), ny.begin() + std::ptrdiff_t(firstId + n));
                          out.nz.assign(nz.begin() + std::ptrdiff_t(firstId), nz.begin() + std::ptrdiff_t(firstId + n));
                          if (options.curvature) {  // as EstimateNormals: replaced, and last
                              std::erase_if(out.attributes, [](const Attribute& a) { return a.name == "curvature"; });
                              out.attributes.emplace_back("curvature", ScalarType::Float32, n);
                              std::copy_n(curvature.begin() + std::ptrdiff_t(firstId), n,
                                          out.attributes.back().As<float>().begin());
                          }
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
    result.writingSeconds = secondsSince(stageStart);
    result.passes = in.Count();
    result.peakAnonymousBytes = in.PeakAnonymous();
    return result;
}

}  // namespace lucent::pipelines
