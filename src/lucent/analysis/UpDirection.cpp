#include "lucent/analysis/UpDirection.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/core.h>

#include "lucent/analysis/Planes.h"

namespace lucent::analysis {
namespace {

constexpr std::size_t kMinSamplePoints = 1000;  // fewer: a handful of points says nothing of up
constexpr double kMinCandidateFraction = 0.08;
constexpr double kMinEndPlaneFraction = 0.02;
constexpr double kEndBand = 0.15;        // of the extent, at the bottom and at the top
constexpr double kFlatRatio = 0.05;      // height below 5% of the width: flat
constexpr double kClearMargin = 1.5;
constexpr double kMedianTie = 0.02;
constexpr double kPerpendicularDegrees = 10;  // within this of 90 degrees
constexpr double kConventionSignDegrees = 45;
constexpr double kConventionSnapDegrees = 5;

// Weighted histograms of the sample's offsets along a unit vector, over at most ~200k
// of its points (quantiles need no more), in 4096 bins.
constexpr int kHistogramBins = 4096;
std::size_t HistogramStride(const SurfaceSample& s) { return std::max<std::size_t>(1, s.Size() / 200000); }

struct OffsetHistogram {
    double lo = 0, width = 1;
    std::vector<double> bins = std::vector<double>(kHistogramBins, 0);
    double total = 0;

    void Add(int bin, double weight) { bins[std::size_t(std::min(kHistogramBins - 1, bin))] += weight, total += weight; }
    // The centre of the first bin where the cumulative weight reaches q of the total;
    // `otherwise` when the histogram is empty (or rounding never reaches it).
    double Quantile(double q, double otherwise) const {
        double sum = 0;
        for (int b = 0; b < kHistogramBins && total > 0; ++b)
            if ((sum += bins[std::size_t(b)]) >= q * total) return lo + (b + 0.5) * width;
        return otherwise;
    }
};

// Weighted 1%, 50% and 99% quantiles of the offsets (exact enough for extents).
struct Spread {
    double low = 0, median = 0, high = 0;
    double Range() const { return high - low; }
};

Spread SpreadAlong(const SurfaceSample& s, const Eigen::Vector3d& axis) {
    const std::size_t stride = HistogramStride(s);
    const Eigen::Vector3f a = axis.cast<float>();
    float lo = a.dot(s.position[0]), hi = lo;
    for (std::size_t i = 0; i < s.Size(); i += stride) lo = std::min(lo, a.dot(s.position[i])), hi = std::max(hi, a.dot(s.position[i]));
    OffsetHistogram h;
    h.lo = double(lo), h.width = std::max(double(hi - lo), 1e-12) / kHistogramBins;
    for (std::size_t i = 0; i < s.Size(); i += stride) h.Add(int(double(a.dot(s.position[i]) - lo) / h.width), s.weight[i]);
    return {h.Quantile(0.01, hi), h.Quantile(0.5, hi), h.Quantile(0.99, hi)};
}

// The weighted median offset of the points strictly between lo and hi (the middle when
// there are none).
double MedianBetween(const SurfaceSample& s, const Eigen::Vector3d& axis, double lo, double hi) {
    const std::size_t stride = HistogramStride(s);
    const Eigen::Vector3f a = axis.cast<float>();
    OffsetHistogram h;
    h.lo = lo, h.width = std::max(hi - lo, 1e-12) / kHistogramBins;
    for (std::size_t i = 0; i < s.Size(); i += stride) {
        const double t = double(a.dot(s.position[i]));
        if (t > lo && t < hi) h.Add(int((t - lo) / h.width), s.weight[i]);
    }
    return h.Quantile(0.5, 0.5 * (lo + hi));
}

void Perpendiculars(const Eigen::Vector3d& a, Eigen::Vector3d& u, Eigen::Vector3d& v) {
    int minor = 0;
    a.cwiseAbs().minCoeff(&minor);
    u = a.cross(Eigen::Vector3d(Eigen::Vector3d::Unit(minor))).normalized();
    v = a.cross(u).normalized();
}

struct Candidate {
    int direction = -1;
    Eigen::Vector3d axis;
    double score = 0;
    Spread along;
    int low = -1;   // the largest plane in the bottom band along axis (index in planes)
    int high = -1;  // ... and in the top band
    std::vector<Plane> planes;
};

}  // namespace

UpConvention ConventionalUp(const PointCloud& cloud) {
    if (cloud.depthCameraImage) return {Eigen::Vector3d(0, -1, 0), "the -Y convention of depth-camera images"};
    return {};
}

Eigen::Vector3d SnapToAxis(const Eigen::Vector3d& v, double degrees) {
    const Eigen::Vector3d n = v.normalized();
    int major = 0;
    n.cwiseAbs().maxCoeff(&major);
    if (std::abs(n[major]) >= std::cos(degrees * std::numbers::pi / 180))
        return Eigen::Vector3d::Unit(major) * (n[major] > 0 ? 1.0 : -1.0);
    return n;
}

std::string FormatDirection(const Eigen::Vector3d& v) {
    for (int d = 0; d < 3; ++d)
        if (v == Eigen::Vector3d::Unit(d) || v == -Eigen::Vector3d::Unit(d))
            return fmt::format("{}{}", v[d] > 0 ? '+' : '-', "XYZ"[d]);
    return fmt::format("{:.4f},{:.4f},{:.4f}", v.x(), v.y(), v.z());
}

UpChoice ChooseUp(const SurfaceSample& s, const NormalClusters& clusters, const UpConvention& convention) {
    UpChoice choice;
    choice.up = convention.up;
    if (s.Size() == 0) {
        choice.reason = "no normals to read it from: " + convention.name;
        return choice;
    }
    if (s.Size() < kMinSamplePoints) {
        choice.reason = fmt::format("too few points with normals ({}) to read it from: {}", s.Size(), convention.name);
        return choice;
    }
    std::vector<Candidate> candidates;
    const double sinPerpendicular = std::sin(kPerpendicularDegrees * std::numbers::pi / 180);
    for (std::size_t k = 0; k < clusters.axis.size(); ++k) {
        if (clusters.fraction[k] < kMinCandidateFraction) continue;
        bool standsOn = false;  // another dominant direction perpendicular to it: walls on a floor
        for (std::size_t j = 0; j < clusters.axis.size(); ++j)
            standsOn |= j != k && std::abs(clusters.axis[j].dot(clusters.axis[k])) <= sinPerpendicular;
        if (!standsOn) continue;
        Candidate c;
        c.direction = int(k), c.axis = clusters.axis[k];
        c.along = SpreadAlong(s, c.axis);
        Eigen::Vector3d u, v;
        Perpendiculars(c.axis, u, v);
        const double width = std::sqrt(SpreadAlong(s, u).Range() * SpreadAlong(s, v).Range());
        if (!(c.along.Range() > kFlatRatio * width)) continue;
        c.planes = FindPlanes(s, clusters, c.direction, c.axis);
        const double band = kEndBand * c.along.Range(), base = c.axis.dot(s.origin);
        for (std::size_t i = 0; i < c.planes.size(); ++i) {
            const Plane& p = c.planes[i];
            if (p.fraction < kMinEndPlaneFraction) continue;
            const double t = p.offset - base;
            if (t <= c.along.low + band && (c.low < 0 || p.fraction > c.planes[std::size_t(c.low)].fraction)) c.low = int(i);
            if (t >= c.along.high - band && (c.high < 0 || p.fraction > c.planes[std::size_t(c.high)].fraction)) c.high = int(i);
        }
        if (c.low < 0 && c.high < 0) continue;
        c.score = clusters.fraction[k] * std::sqrt(width / c.along.Range());
        candidates.push_back(std::move(c));
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
    if (candidates.empty()) {
        choice.reason = "no direction with floors or ground at its ends and walls across it: " + convention.name;
        return choice;
    }
    const Candidate& best = candidates[0];
    const double margin = candidates.size() > 1 ? best.score / candidates[1].score : 0;
    if (candidates.size() > 1 && margin < kClearMargin) {
        choice.reason = fmt::format("no clear answer ({} directions with end planes, the best only {:.2f}x the next): {}",
                                    candidates.size(), margin, convention.name);
        return choice;
    }

    // The sign. A plane at one end only: that end is the ground or the floor (the top of a
    // scene is open: roof slopes, trees). Planes at both ends (a floor and a ceiling):
    // the floor is the end the other points crowd toward (furniture stands on floors).
    Eigen::Vector3d up = best.axis;
    std::string sign;
    if (best.low >= 0 && best.high < 0) {
        sign = "ground or floor at its lower end";
    } else if (best.high >= 0 && best.low < 0) {
        up = -up, sign = "ground or floor at its lower end";
    } else if (std::abs(best.axis.dot(convention.up)) >= std::cos(kConventionSignDegrees * std::numbers::pi / 180)) {
        // Planes at both ends and an axis near the convention's: a ceiling or a roof at the
        // top is as likely as a floor, and the crowding below is weak evidence against a
        // convention that is rarely wrong about its sign.
        if (up.dot(convention.up) < 0) up = -up;
        sign = "planes at both ends, the sign of " + convention.name;
    } else {
        const double base = best.axis.dot(s.origin);
        const double floorA = best.planes[std::size_t(best.low)].offset - base;
        const double floorB = best.planes[std::size_t(best.high)].offset - base;
        const double middle = 0.5 * (floorA + floorB), tie = kMedianTie * (floorB - floorA);
        const double median = MedianBetween(s, best.axis, floorA + 2 * s.voxelSize, floorB - 2 * s.voxelSize);
        if (median < middle - tie) sign = "floor and ceiling at its ends, the rest nearer the floor";
        else if (median > middle + tie) up = -up, sign = "floor and ceiling at its ends, the rest nearer the floor";
        else {
            if (up.dot(convention.up) < 0) up = -up;
            sign = "floor and ceiling at its ends, the sign of " + convention.name;
        }
    }
    // Near the convention: the convention itself (sloped ground, a plinth off level; a
    // georeferenced scan is Z-up exactly). Else near an axis: that axis.
    const Eigen::Vector3d unit = up.normalized();
    const double offConvention = std::acos(std::clamp(unit.dot(convention.up), -1.0, 1.0)) * 180 / std::numbers::pi;
    const bool toConvention = offConvention <= kConventionSnapDegrees;
    const Eigen::Vector3d snapped = toConvention ? convention.up : SnapToAxis(up);
    const double offAxis = std::acos(std::clamp(snapped.dot(unit), -1.0, 1.0)) * 180 / std::numbers::pi;
    choice.up = snapped;
    choice.fromData = true;
    choice.reason = fmt::format("planes at its ends, {:.0f}% of the surface faces along it, ", 100 * clusters.fraction[std::size_t(best.direction)]);
    choice.reason += candidates.size() > 1 ? fmt::format("{:.1f}x the next candidate", margin) : "the only candidate";
    choice.reason += "; " + sign;
    if (toConvention && snapped != unit)
        choice.reason += fmt::format("; {:.1f} deg from {}, taken as it", offAxis, convention.name);
    else if (snapped != unit)
        choice.reason += fmt::format("; snapped to the axis ({:.1f} deg off)", offAxis);
    return choice;
}

}  // namespace lucent::analysis
