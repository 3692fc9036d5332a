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

Result<void> EstimateMissingNormals(PointCloud& cloud, int threads, const JobControl& job, bool curvature) {
    if (cloud.HasNormals()) return {};
    // The defaults of `lucent normals`: the image is the one rendering its output would give.
    index::NormalOptions options;
    options.threads = threads;
    options.cancel = job.cancel;
    options.curvature = curvature;
    auto normals = index::EstimateNormals(cloud, options, job.progress);
    LUCENT_TRY(normals);
    job.Warn(fmt::format("the cloud has no normals: estimated them by PCA over a radius of {:.6g} ({:.1f} neighbours "
                         "on average, {} points without a normal); save them with `lucent normals` to skip this",
                         normals->radius, normals->meanNeighbours, normals->zeroNormals));
    return {};
}

Result<std::span<const float>> EnsureCurvature(PointCloud& cloud, int threads, const JobControl& job) {
    const auto floats = [&]() -> const std::vector<float>* {
        const Attribute* a = cloud.FindAttribute("curvature");
        return a && a->Type() == ScalarType::Float32 ? &a->As<float>() : nullptr;
    };
    if (const auto* c = floats()) return std::span<const float>(*c);
    if (cloud.FindAttribute("curvature"))
        return Fail("edges: the cloud's attribute 'curvature' is not float32 (write it with `lucent normals --curvature`)");
    index::NormalOptions options;
    options.threads = threads;
    options.cancel = job.cancel;
    options.curvature = true;
    PointCloud positions;  // the file's normals stay; only the surface variation is wanted
    positions.origin = cloud.origin;
    positions.x = cloud.x, positions.y = cloud.y, positions.z = cloud.z;
    auto summary = index::EstimateNormals(positions, options, job.progress);
    LUCENT_TRY(summary);
    cloud.attributes.push_back(std::move(*positions.FindAttribute("curvature")));
    job.Warn(fmt::format("the cloud has no surface variation for --edges: estimated it by PCA over a radius of {:.6g}; "
                         "save it with `lucent normals --curvature` to skip this", summary->radius));
    return std::span<const float>(floats()->data(), floats()->size());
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
