#include "lucent/pipelines/StoreySlab.h"

#include <cmath>

namespace lucent::pipelines {
namespace {

constexpr double kStoreyMarginFraction = 0.03;

}  // namespace

std::optional<ClipSlab> StoreySlab(const analysis::SceneOrientations& o, const Eigen::Vector3d& point) {
    const analysis::DominantDirection* level = nullptr;
    for (const analysis::DominantDirection* d : analysis::DirectionsOfKind(o, analysis::SurfaceKind::Horizontal))
        if (!level || std::abs(d->normal.dot(o.up)) > std::abs(level->normal.dot(o.up))) level = d;
    if (!level || level->planes.size() < 2) return std::nullopt;
    const auto& planes = level->planes;  // by offset along level->normal
    const double height = level->normal.dot(point);
    std::size_t floor = 0;
    for (std::size_t k = 0; k + 1 < planes.size(); ++k)
        if (planes[k].offset <= height) floor = k;
    const double bottom = planes[floor].offset, top = planes[floor + 1].offset;
    const double margin = kStoreyMarginFraction * (top - bottom);
    ClipSlab slab;
    slab.normal = level->normal;
    slab.offset = bottom - margin;
    slab.thickness = top - bottom;
    return slab;
}

}  // namespace lucent::pipelines
