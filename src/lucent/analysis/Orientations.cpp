#include "lucent/analysis/Orientations.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace lucent::analysis {

std::string_view Name(SurfaceKind kind) {
    switch (kind) {
    case SurfaceKind::Horizontal: return "horizontal";
    case SurfaceKind::Vertical: return "vertical";
    case SurfaceKind::Oblique: return "oblique";
    }
    return "oblique";
}

SceneOrientations AnalyseOrientations(const SurfaceSample& sample, const OrientationOptions& options) {
    SceneOrientations out;
    out.samplePoints = sample.Size();
    out.angleDegrees = options.clusters.angleDegrees;
    const NormalClusters clusters = ClusterNormals(sample, options.clusters);
    if (options.givenUp) {
        out.up = options.givenUp->normalized();
        out.upReason = "given";
    } else {
        const UpChoice choice = ChooseUp(sample, clusters, options.convention);
        out.up = choice.up, out.upReason = choice.reason, out.upFromData = choice.fromData;
    }

    const double cosAngle = std::cos(options.clusters.angleDegrees * std::numbers::pi / 180);
    const double sinAngle = std::sin(options.clusters.angleDegrees * std::numbers::pi / 180);
    std::vector<int> order(clusters.axis.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = int(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return clusters.fraction[std::size_t(a)] > clusters.fraction[std::size_t(b)]; });
    for (int k : order) {
        DominantDirection d;
        d.normal = clusters.axis[std::size_t(k)];
        d.fraction = clusters.fraction[std::size_t(k)];
        const double along = d.normal.dot(out.up);
        d.kind = std::abs(along) >= cosAngle ? SurfaceKind::Horizontal
                 : std::abs(along) <= sinAngle ? SurfaceKind::Vertical
                                               : SurfaceKind::Oblique;
        if (d.kind == SurfaceKind::Vertical) {
            int major = 0;
            d.normal.cwiseAbs().maxCoeff(&major);
            if (d.normal[major] < 0) d.normal = -d.normal;
        } else if (along < 0) {
            d.normal = -d.normal;
        }
        d.planes = FindPlanes(sample, clusters, k, d.normal, options.planes);
        out.directions.push_back(std::move(d));
    }
    return out;
}

std::vector<const DominantDirection*> DirectionsOfKind(const SceneOrientations& o, SurfaceKind kind) {
    std::vector<const DominantDirection*> out;
    for (const auto& d : o.directions)
        if (d.kind == kind) out.push_back(&d);
    return out;
}

}  // namespace lucent::analysis
