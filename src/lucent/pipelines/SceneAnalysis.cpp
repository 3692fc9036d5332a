#include "lucent/pipelines/SceneAnalysis.h"

#include <chrono>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "lucent/index/NormalEstimation.h"

namespace lucent::pipelines {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json ToJson(const analysis::SceneOrientations& o) {
    nlohmann::json j;
    j["up"] = Vec(o.up);
    j["up_reason"] = o.upReason;
    j["directions"] = nlohmann::json::array();
    for (const auto& d : o.directions) {
        nlohmann::json jd;
        jd["normal"] = Vec(d.normal);
        jd["fraction"] = d.fraction;
        jd["kind"] = std::string(analysis::Name(d.kind));
        jd["planes"] = nlohmann::json::array();
        for (const auto& p : d.planes)
            jd["planes"].push_back({{"offset", p.offset}, {"fraction", p.fraction}, {"extent_min", Vec(p.extentMin)},
                                    {"extent_max", Vec(p.extentMax)}});
        j["directions"].push_back(jd);
    }
    return j;
}

}  // namespace

std::string OrientationsJson(const analysis::SceneOrientations& orientations) { return ToJson(orientations).dump(2); }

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
