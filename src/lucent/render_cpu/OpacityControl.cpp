#include "lucent/render_cpu/OpacityControl.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include <fmt/core.h>
#include <nanoflann.hpp>
#include <omp.h>

#include "lucent/core/Random.h"

namespace lucent::render_cpu {
namespace {

// nanoflann reads the cloud's columns in place.
struct CloudAdaptor {
    const PointCloud& cloud;
    std::size_t kdtree_get_point_count() const { return cloud.Size(); }
    float kdtree_get_pt(std::size_t i, std::size_t dim) const {
        return dim == 0 ? cloud.x[i] : dim == 1 ? cloud.y[i] : cloud.z[i];
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>, CloudAdaptor, 3,
                                                   std::uint32_t>;

}  // namespace

std::vector<float> EstimateAreaPerPoint(const PointCloud& cloud, int neighbours, int threads,
                                        const ProgressFn& progress) {
    const std::size_t n = cloud.Size();
    std::vector<float> area(n, 0.f);
    if (n < 2) return area;
    const std::size_t k = std::min<std::size_t>(std::size_t(std::max(neighbours, 1)), n - 1);
    CloudAdaptor adaptor{cloud};
    ReportProgress(progress, "estimating point density", 0.0);
    KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();
    ReportProgress(progress, "estimating point density", 0.2);
    std::atomic<std::size_t> done{0};
    const int threadCount = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(threadCount)
    {
        std::vector<std::uint32_t> index(k + 1);
        std::vector<float> distSquared(k + 1);
#pragma omp for schedule(dynamic, 4096)
        for (std::size_t i = 0; i < n; ++i) {
            const float query[3] = {cloud.x[i], cloud.y[i], cloud.z[i]};
            // k + 1: the point itself comes back first (distance 0).
            const std::size_t found = tree.knnSearch(query, k + 1, index.data(), distSquared.data());
            const float rk2 = found ? distSquared[found - 1] : 0.f;
            area[i] = float(std::numbers::pi) * rk2 / float(std::max<std::size_t>(found - 1, 1));
            if (progress && (i & 0xFFFF) == 0 && omp_get_thread_num() == 0)
                progress("estimating point density", 0.2 + 0.8 * double(done.load()) / double(n));
            if ((i & 0xFFF) == 0) done += 0x1000;
        }
    }
    ReportProgress(progress, "estimating point density", 1.0);
    return area;
}

Result<Multiplicities> MultiplicitiesForOpacity(std::span<const float> areaPerPoint, const OpacityOptions& o) {
    if (!(o.opacity > 0.0 && o.opacity < 1.0))
        return Fail(fmt::format("--opacity must lie in (0, 1), got {}", o.opacity));
    if (!(o.crossSection > 0.0)) return Fail("point cross-section must be positive");
    Multiplicities result;
    result.perPoint.resize(areaPerPoint.size());
    const double factor = -double(o.repeat) * std::log(1.0 - o.opacity) / o.crossSection;
    double sum = 0;
    std::size_t capped = 0;
#pragma omp parallel for schedule(static) reduction(+ : sum, capped)
    for (std::size_t i = 0; i < areaPerPoint.size(); ++i) {
        double m = factor * double(areaPerPoint[i]);
        // A point with no measurable neighbourhood (duplicates): draw it once.
        if (!(m > 0.0) || !std::isfinite(m)) m = 1.0;
        sum += m;
        if (m > double(o.repeat)) {
            m = double(o.repeat);
            ++capped;
        }
        const double lo = std::floor(m);
        const bool up = double(UnitFloat(HashIndex(o.seed, i, 7))) < m - lo;
        result.perPoint[i] = std::uint16_t(lo + (up ? 1.0 : 0.0));
    }
    result.capped = capped;
    result.mean = areaPerPoint.empty() ? 0.0 : sum / double(areaPerPoint.size());
    return result;
}

double SpbrOpacity(double crossSection, double surfaceArea, double points, int repeat) {
    return 1.0 - std::pow(1.0 - crossSection / surfaceArea, points / double(repeat));
}

}  // namespace lucent::render_cpu
