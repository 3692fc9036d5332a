#include "lucent/analysis/Planes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lucent::analysis {
namespace {

constexpr std::size_t kWindowHalf = 2;    // a plane: five bins
constexpr std::size_t kSuppressMargin = 2;  // bins cleared beyond a plane, so the next one starts clear of it
constexpr double kGrowShare = 0.25;      // a neighbouring bin joins a plane holding this share of its peak bin
constexpr std::size_t kMaxSlabBins = 40;  // ... up to this thickness (4 voxel sides)
constexpr std::size_t kMaxBins = 1 << 20;

}  // namespace

std::vector<Plane> FindPlanes(const SurfaceSample& s, const NormalClusters& clusters, int direction,
                              const Eigen::Vector3d& normal, const PlaneOptions& options) {
    std::vector<Plane> planes;
    const double base = normal.dot(s.origin);
    const Eigen::Vector3f nf = normal.cast<float>();
    const std::vector<std::uint32_t>& members = clusters.members[std::size_t(direction)];
    if (members.empty() || !(s.totalWeight > 0)) return planes;
    std::vector<float> offset(members.size());
    for (std::size_t k = 0; k < members.size(); ++k) offset[k] = nf.dot(s.position[members[k]]);
    const auto [lo, hi] = std::minmax_element(offset.begin(), offset.end());
    const double lowest = *lo, range = double(*hi) - lowest;

    const double width = std::max({s.voxelSize / 10, range / double(kMaxBins - 1), 1e-9});
    const std::size_t bins = std::size_t(range / width) + 1;
    std::vector<std::uint32_t> binOf(members.size());
    std::vector<double> histogram(bins, 0);
    for (std::size_t k = 0; k < members.size(); ++k) {
        binOf[k] = std::uint32_t(std::min(bins - 1, std::size_t((double(offset[k]) - lowest) / width)));
        histogram[binOf[k]] += s.weight[members[k]];
    }

    const auto window = [&](std::size_t c) {
        double w = 0;
        for (std::size_t b = c >= kWindowHalf ? c - kWindowHalf : 0; b <= std::min(bins - 1, c + kWindowHalf); ++b)
            w += histogram[b];
        return w;
    };
    constexpr std::int32_t kNoPlane = -1;
    std::vector<std::int32_t> planeOfBin(bins, kNoPlane);
    int found = 0;
    while (found < options.maxPlanes) {
        std::size_t best = 0;
        double bestWeight = 0;
        for (std::size_t c = 0; c < bins; ++c)
            if (const double w = window(c); w > bestWeight) bestWeight = w, best = c;
        if (bestWeight < options.minFraction * s.totalWeight) break;
        std::size_t first = best >= kWindowHalf ? best - kWindowHalf : 0, last = std::min(bins - 1, best + kWindowHalf);
        double peakBin = 0;
        for (std::size_t b = first; b <= last; ++b) peakBin = std::max(peakBin, histogram[b]);
        // Grow over neighbouring bins that are still well filled: a plane not quite
        // parallel to the direction (a ceiling off level by a degree) spreads its offsets.
        // A gap (the inside of a slab or a wall) stops it.
        const auto filled = [&](std::size_t b) { return planeOfBin[b] == kNoPlane && histogram[b] >= kGrowShare * peakBin; };
        while (first > 0 && last - first < kMaxSlabBins && filled(first - 1)) --first;
        while (last + 1 < bins && last - first < kMaxSlabBins && filled(last + 1)) ++last;
        for (std::size_t b = first; b <= last; ++b)
            if (planeOfBin[b] == kNoPlane) planeOfBin[b] = found;
        for (std::size_t b = first >= kSuppressMargin ? first - kSuppressMargin : 0; b <= std::min(bins - 1, last + kSuppressMargin); ++b)
            histogram[b] = 0;
        ++found;
    }

    planes.resize(std::size_t(found));
    std::vector<double> weight(std::size_t(found), 0), weightedOffset(std::size_t(found), 0);
    for (Plane& p : planes) {
        p.extentMin = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
        p.extentMax = -p.extentMin;
    }
    for (std::size_t k = 0; k < members.size(); ++k) {
        const std::int32_t plane = planeOfBin[binOf[k]];
        if (plane == kNoPlane) continue;
        const std::size_t j = std::size_t(plane);
        const double w = s.weight[members[k]];
        weight[j] += w, weightedOffset[j] += w * double(offset[k]);
        const Eigen::Vector3d world = s.origin + s.position[members[k]].cast<double>();
        planes[j].extentMin = planes[j].extentMin.cwiseMin(world), planes[j].extentMax = planes[j].extentMax.cwiseMax(world);
    }
    for (std::size_t j = 0; j < planes.size(); ++j) {
        planes[j].offset = base + weightedOffset[j] / weight[j];
        planes[j].fraction = weight[j] / s.totalWeight;
    }
    std::sort(planes.begin(), planes.end(), [](const Plane& a, const Plane& b) { return a.offset < b.offset; });
    return planes;
}

}  // namespace lucent::analysis
