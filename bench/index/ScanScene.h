#pragma once
// A scanned-building-like cloud for benchmarks: ground, a block of gabled buildings
// and tree crowns, sampled at a uniform density with scanner-like noise along the
// surface normal. Points come surface by surface (as a scanner delivers patches), in
// random order within a surface. Counter-based randomness: the same cloud for any
// thread count, generated in parallel.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Random.h"

namespace lucent::bench {

struct ScanScene {
    PointCloud cloud;
    double radius = 0;  // a ball of this radius holds about 20 points on a flat surface
};

namespace detail {
struct Patch {
    Eigen::Vector3f corner, u, v;  // a parallelogram corner + s u + t v
};
struct Crown {
    Eigen::Vector3f centre;
    float radius;
};
}  // namespace detail

// withNormals: also fill nx, ny, nz with the true normals (zero on tree crowns, whose
// foliage has none).
inline ScanScene MakeScanScene(std::size_t points, std::uint64_t seed = 1, bool withNormals = false) {
    using detail::Crown;
    using detail::Patch;
    std::vector<Patch> patches{{{-60, -40, 0}, {120, 0, 0}, {0, 80, 0}}};  // ground
    for (int b = 0; b < 12; ++b) {
        const float x0 = -50 + float(b % 4) * 26, y0 = b < 4 ? -30.f : b < 8 ? -5.f : 20.f;
        const float w = 14 + float(b % 3) * 3, d = 10 + float(b % 2) * 2, h = 9 + float(b % 5) * 2, ridge = 3;
        patches.push_back({{x0, y0, 0}, {w, 0, 0}, {0, 0, h}});
        patches.push_back({{x0, y0 + d, 0}, {0, 0, h}, {w, 0, 0}});
        patches.push_back({{x0, y0, 0}, {0, 0, h}, {0, d, 0}});
        patches.push_back({{x0 + w, y0, 0}, {0, d, 0}, {0, 0, h}});
        patches.push_back({{x0, y0, h}, {w, 0, 0}, {0, d / 2, ridge}});
        patches.push_back({{x0, y0 + d, h}, {0, -d / 2, ridge}, {w, 0, 0}});
    }
    std::vector<Crown> crowns;
    for (int t = 0; t < 10; ++t) crowns.push_back({{-55 + float(t) * 12, 36, 7}, 2.5f + float(t % 3)});

    std::vector<double> areas;
    for (const Patch& p : patches) areas.push_back(double(p.u.cross(p.v).norm()));
    for (const Crown& c : crowns) areas.push_back(4 * std::numbers::pi * double(c.radius) * double(c.radius));
    double total = 0;
    for (double a : areas) total += a;
    std::vector<std::size_t> firstPoint{0};  // surface s owns points [firstPoint[s], firstPoint[s + 1])
    double cumulative = 0;
    for (double a : areas) firstPoint.push_back(std::size_t(std::llround((cumulative += a) / total * double(points))));

    ScanScene scene;
    const double density = double(points) / total;  // points per square unit
    scene.radius = std::sqrt(20.0 / (std::numbers::pi * density));
    const float noise = 0.002f, crownNoise = 0.3f;  // metres: a scanner; foliage
    PointCloud& cloud = scene.cloud;
    cloud.Resize(points);
    if (withNormals) cloud.nx.assign(points, 0.f), cloud.ny.assign(points, 0.f), cloud.nz.assign(points, 0.f);
    const auto gauss = [&](std::size_t i, std::uint64_t stream) {  // Box-Muller
        const float u1 = std::max(UnitFloat(HashIndex(seed, i, stream)), 1e-7f);
        const float u2 = UnitFloat(HashIndex(seed, i, stream + 1));
        return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi_v<float> * u2);
    };
#pragma omp parallel for schedule(static)
    for (std::size_t s = 0; s < areas.size(); ++s) {
        for (std::size_t i = firstPoint[s]; i < firstPoint[s + 1]; ++i) {
            const float a = UnitFloat(HashIndex(seed, i, 1)), b = UnitFloat(HashIndex(seed, i, 2));
            Eigen::Vector3f p;
            if (s < patches.size()) {
                const Patch& patch = patches[s];
                const Eigen::Vector3f normal = patch.u.cross(patch.v).normalized();
                p = patch.corner + a * patch.u + b * patch.v + noise * gauss(i, 3) * normal;
                if (withNormals) cloud.nx[i] = normal.x(), cloud.ny[i] = normal.y(), cloud.nz[i] = normal.z();
            } else {
                const Crown& crown = crowns[s - patches.size()];
                const float z = 2 * a - 1, phi = 2 * std::numbers::pi_v<float> * b, r = std::sqrt(1 - z * z);
                const Eigen::Vector3f d(r * std::cos(phi), r * std::sin(phi), z);
                p = crown.centre + (crown.radius + crownNoise * gauss(i, 3)) * d;
            }
            cloud.x[i] = p.x(), cloud.y[i] = p.y(), cloud.z[i] = p.z();
        }
    }
    return scene;
}

}  // namespace lucent::bench
