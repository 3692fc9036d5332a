#include "lucent/pipelines/SceneAnalysis.h"

#include <chrono>

#include <fmt/core.h>

#include "lucent/index/NormalEstimation.h"

namespace lucent::pipelines {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Result<void> EstimateMissingNormals(PointCloud& cloud, int threads, const JobControl& job) {
    if (cloud.HasNormals()) return {};
    // The defaults of `lucent normals`: the image is the one rendering its output would give.
    index::NormalOptions options;
    options.threads = threads;
    options.cancel = job.cancel;
    auto normals = index::EstimateNormals(cloud, options, job.progress);
    LUCENT_TRY(normals);
    job.Warn(fmt::format("the cloud has no normals: estimated them by PCA over a radius of {:.6g} ({:.1f} neighbours "
                         "on average, {} points without a normal); save them with `lucent normals` to skip this",
                         normals->radius, normals->meanNeighbours, normals->zeroNormals));
    return {};
}

analysis::SceneOrientations OrientationsOf(const PointCloud& cloud, const std::optional<Eigen::Vector3d>& givenUp) {
    analysis::OrientationOptions options;
    options.givenUp = givenUp;
    options.convention = analysis::ConventionalUp(cloud);
    return analysis::AnalyseOrientations(analysis::SampleSurface(cloud), options);
}

Result<SceneAnalysis> AnalyseScene(PointCloud& cloud, const std::optional<Eigen::Vector3d>& givenUp, int threads,
                                   const JobControl& job) {
    SceneAnalysis out;
    const auto start = std::chrono::steady_clock::now();
    out.estimatedNormals = !cloud.HasNormals();
    LUCENT_TRY(EstimateMissingNormals(cloud, threads, job));
    if (IsCancelled(job.cancel)) return Fail("cancelled");
    out.secondsNormals = SecondsSince(start);
    const auto analysisStart = std::chrono::steady_clock::now();
    out.orientations = OrientationsOf(cloud, givenUp);
    out.secondsAnalysis = SecondsSince(analysisStart);
    return out;
}

}  // namespace lucent::pipelines
