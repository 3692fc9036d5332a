#include "lucent/viewer/HighlightList.h"

#include <fmt/core.h>

#include "lucent/analysis/SceneLights.h"

namespace lucent::viewer {

std::vector<HighlightRow> HighlightRows(const analysis::SceneOrientations& o) {
    using analysis::SurfaceKind;
    const auto sum = [&](SurfaceKind kind) {
        double f = 0;
        for (const auto* d : analysis::DirectionsOfKind(o, kind)) f += d->fraction;
        return f;
    };
    std::vector<HighlightRow> rows;
    const double horizontal = sum(SurfaceKind::Horizontal), slopes = sum(SurfaceKind::Oblique);
    const auto walls = analysis::DirectionsOfKind(o, SurfaceKind::Vertical);
    rows.push_back({"floors", "floors", horizontal});
    rows.push_back({"ceilings", "ceilings", horizontal});
    if (!walls.empty()) rows.push_back({"walls-1", "walls-1", walls[0]->fraction});
    if (walls.size() > 1) {
        rows.push_back({"walls-2", "walls-2", walls[1]->fraction});
        rows.push_back({"walls (both)", "walls", walls[0]->fraction + walls[1]->fraction});
    }
    if (slopes > 0) rows.push_back({"roof", "roof", slopes});
    for (std::size_t k = 0; k < o.directions.size(); ++k) {
        const auto& d = o.directions[k];
        const std::string name = fmt::format("dir:{}", k);
        rows.push_back({fmt::format("{} {}", name, analysis::Name(d.kind)), name, d.fraction});
        for (const auto& p : d.planes)
            rows.push_back({fmt::format("plane at {:.3f}", p.offset), name, p.fraction, true, p.offset});
    }
    return rows;
}

Result<Eigen::Vector3d> HighlightDirection(const HighlightRow& row, const analysis::SceneOrientations& o,
                                           const camera::Camera& camera) {
    auto d = analysis::ResolveSceneLight(row.light, o, camera);
    LUCENT_TRY(d);
    if (!row.plane) return *d;
    return Eigen::Vector3d(d->dot(camera.eye) >= row.offset ? *d : Eigen::Vector3d(-*d));
}

}  // namespace lucent::viewer
