#include "lucent/pipelines/NormalsFirst.h"

#include <atomic>
#include <chrono>
#include <system_error>

#include <fmt/core.h>
#include <unistd.h>

#include "lucent/index/NormalEstimation.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/OutOfCoreNormals.h"
#include "lucent/pipelines/OutOfCorePasses.h"

namespace lucent::pipelines {
namespace {

// Removes the file on every way out of the scope (where `owner`: on ranks, rank 0 made it).
struct RemovedOnExit {
    std::filesystem::path path;
    bool owner = true;
    ~RemovedOnExit() {
        std::error_code ignored;
        if (owner) std::filesystem::remove(path, ignored);
    }
};

bool IsLas(const std::filesystem::path& input) {
    const std::string ext = io::LowerExtension(input);
    return ext == ".las" || ext == ".laz";
}

}  // namespace

Result<bool> FileHasNormals(const std::filesystem::path& input) {
    io::ReadOptions peek;
    peek.endRecord = 1;                // the first block says which columns every block has
    peek.sixteenBitColour = false;     // LAS: no scan for the colour depth, which does not matter here
    bool normals = false, any = false;
    auto read = io::StreamPointCloud(input, peek, [&](const PointCloud& block, std::uint64_t) -> Result<void> {
        normals = block.HasNormals(), any = true;
        return {};
    });
    if (!read) return Fail(read.error());
    return any && normals;
}

Result<bool> NeedsNormalsFirst(std::span<const std::filesystem::path> inputs, const RenderRequest& request) {
    if (inputs.size() != 1 || !RenderReadsNormals(request)) return false;
    auto hasNormals = FileHasNormals(inputs[0]);
    if (!hasNormals) return Fail(hasNormals.error());
    return !*hasNormals;
}

Result<void> WithNormalsFirst(const std::filesystem::path& input, const RenderRequest& request, const MemoryPlan& plan,
                              const JobControl& job,
                              const std::function<Result<void>(const std::filesystem::path&)>& render,
                              const RankGroup* ranks) {
    // In core the clip comes first and the normals are estimated on what it keeps.
    if (request.clip.Active())
        return Fail(input.string() + ": out of core, a clip needs normals in the file (lucent normals writes them)");
    if (ranks && !NormalsFirstOnRanks(input, ranks))
        return Fail(input.string() + ": ranks estimate the normals of a PLY or text file of enough points only");
    const bool las = IsLas(input);
    static std::atomic<int> serial{0};
    // One name on every rank: rank 0's process id.
    std::uint64_t name[2] = {std::uint64_t(::getpid()), std::uint64_t(serial++)};
    if (ranks) ranks->Broadcast(std::as_writable_bytes(std::span(name)), 0);
    const std::filesystem::path folder = plan.tempFolder.empty() ? std::filesystem::path(".") : plan.tempFolder;
    const RemovedOnExit withNormals{folder / fmt::format(".lucent-normals-{}-{}{}", name[0], name[1], las ? ".las" : ".ply"),
                                    !ranks || ranks->Rank() == 0};

    index::NormalOptions options;  // the defaults of `lucent normals`, as EstimateMissingNormals uses them
    options.threads = request.threads;
    options.cancel = job.cancel;
    auto normalsPlan = PlanNormalsMemory({&input, 1}, withNormals.path, options, plan.budget, true);
    if (!normalsPlan) return Fail(normalsPlan.error());
    normalsPlan->tempFolder = plan.tempFolder;
    const auto start = std::chrono::steady_clock::now();
    auto normals = EstimateNormalsOutOfCore(input, withNormals.path, options, *normalsPlan, job, ranks);
    if (!normals) return Fail(normals.error());  // agreed on ranks
    job.Warn(fmt::format("the cloud has no normals: estimated them {} by PCA over a radius of {:.6g} ({} points "
                         "without a normal) into a temporary file, in {:.1f} s; save them with `lucent normals` to skip this",
                         ranks ? fmt::format("on {} ranks", ranks->Count()) : std::string("out of core"),
                         normals->normals.radius, normals->normals.zeroNormals,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
    LUCENT_TRY(render(withNormals.path));
    // Every rank is done reading before rank 0 removes the file.
    return ranks ? ranks->Agree(Result<void>()) : Result<void>();
}

bool NormalsFirstOnRanks(const std::filesystem::path& input, const RankGroup* ranks) {
    if (!ranks || ranks->Count() < 2 || IsLas(input)) return false;
    const auto records = CountRecords({&input, 1});
    return records && SplitsAcrossRanks(*records, ranks);
}

}  // namespace lucent::pipelines
