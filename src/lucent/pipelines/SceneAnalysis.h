#pragma once
// A cloud's orientations as a job: normals first when it has none (Step 1 with the
// defaults of `lucent normals`), then the sample and the analysis (analysis/). Behind
// `lucent planes`, `--up auto`, the named lights and the viewer's Highlight list.
// Stable API: AnalyseScene, OrientationsJson.
#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "lucent/analysis/Orientations.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

struct SceneAnalysis {
    analysis::SceneOrientations orientations;
    bool estimatedNormals = false;
    double secondsNormals = 0, secondsAnalysis = 0;
};

// Adds normals to `cloud` when it has none (non-finite points must be dropped before,
// see index::DropNonFinitePoints), then analyses it. `givenUp` set: up is that.
Result<SceneAnalysis> AnalyseScene(PointCloud& cloud, const std::optional<Eigen::Vector3d>& givenUp, int threads,
                                   const JobControl& job = {});

// The orientations of a cloud that has normals, with the convention of its format for
// when the data give no clear up. `givenUp` set: up is that.
analysis::SceneOrientations OrientationsOf(const PointCloud& cloud, const std::optional<Eigen::Vector3d>& givenUp);

// The orientations as `lucent planes --json` prints them (and the Python bindings return):
// up, up_reason, directions [{normal, fraction, kind, planes [{offset, fraction,
// extent_min, extent_max}]}], indented by 2.
std::string OrientationsJson(const analysis::SceneOrientations& orientations);

// Normals by Step 1 with the defaults of `lucent normals`, with the note RenderCloud gives;
// `curvature`: the "curvature" attribute too (as `lucent normals --curvature`).
Result<void> EstimateMissingNormals(PointCloud& cloud, int threads, const JobControl& job, bool curvature = false);

// The surface variation --edges reads: the cloud's float "curvature" attribute when it
// has one, else estimated as `lucent normals --curvature` would (on a copy of the
// positions when the cloud has normals, which are kept) and added, with a note.
Result<std::span<const float>> EnsureCurvature(PointCloud& cloud, int threads, const JobControl& job);

}  // namespace lucent::pipelines
