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

namespace lucent::pipelines {
namespace {

// Removes the file on every way out of the scope.
struct RemovedOnExit {
    std::filesystem::path path;
    ~RemovedOnExit() {
        std::error_code ignored;
        std::filesystem::remove(path, ignored);
    }
};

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

Result<void> WithNormalsFirst(const std::filesystem::path& input, const RenderRequest& request, const MemoryPlan& plan,
                              const JobControl& job,
                              const std::function<Result<void>(const std::filesystem::path&)>& render) {
    // In core the clip comes first and the normals are estimated on what it keeps.
    if (request.clip.Active())
        return Fail(input.string() + ": out of core, a clip needs normals in the file (lucent normals writes them)");
    const std::string ext = io::LowerExtension(input);
    const bool las = ext == ".las" || ext == ".laz";
    static std::atomic<int> serial{0};
    const std::filesystem::path folder = plan.tempFolder.empty() ? std::filesystem::path(".") : plan.tempFolder;
    const RemovedOnExit withNormals{folder / fmt::format(".lucent-normals-{}-{}{}", ::getpid(), serial++, las ? ".las" : ".ply")};

    index::NormalOptions options;  // the defaults of `lucent normals`, as EstimateMissingNormals uses them
    options.threads = request.threads;
    options.cancel = job.cancel;
    auto normalsPlan = PlanNormalsMemory({&input, 1}, withNormals.path, options, plan.budget, true);
    if (!normalsPlan) return Fail(normalsPlan.error());
    normalsPlan->tempFolder = plan.tempFolder;
    const auto start = std::chrono::steady_clock::now();
    auto normals = EstimateNormalsOutOfCore(input, withNormals.path, options, *normalsPlan, job);
    if (!normals) return Fail(normals.error());
    job.Warn(fmt::format("the cloud has no normals: estimated them out of core by PCA over a radius of {:.6g} ({} points "
                         "without a normal) into a temporary file, in {:.1f} s; save them with `lucent normals` to skip this",
                         normals->normals.radius, normals->normals.zeroNormals,
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()));
    return render(withNormals.path);
}

}  // namespace lucent::pipelines
