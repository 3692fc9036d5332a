#pragma once
// Small seeded generators of surfaces with known normals, for the index tests.
// Each point carries its true normal in nx, ny, nz (unit).
#include <cmath>
#include <cstdint>
#include <numbers>

#include <Eigen/Geometry>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Random.h"

namespace lucent::index::test {

class SceneBuilder {
public:
    explicit SceneBuilder(std::uint64_t seed, float noise = 0) : rng_(seed), noise_(noise) {}

    void Add(const Eigen::Vector3f& p, const Eigen::Vector3f& normal) {
        const Eigen::Vector3f q = p + normal * (noise_ > 0 ? noise_ * Gauss() : 0.f);
        cloud_.x.push_back(q.x()), cloud_.y.push_back(q.y()), cloud_.z.push_back(q.z());
        cloud_.nx.push_back(normal.x()), cloud_.ny.push_back(normal.y()), cloud_.nz.push_back(normal.z());
    }
    // A parallelogram corner + s u + t v, s, t in [0, 1), at `density` points per unit area.
    void Parallelogram(const Eigen::Vector3f& corner, const Eigen::Vector3f& u, const Eigen::Vector3f& v, float density) {
        const Eigen::Vector3f normal = u.cross(v).normalized();
        const int count = int(std::lround(u.cross(v).norm() * density));
        for (int i = 0; i < count; ++i) Add(corner + Uniform() * u + Uniform() * v, normal);
    }
    void Sphere(const Eigen::Vector3f& centre, float radius, int count) {
        for (int i = 0; i < count; ++i) {
            Eigen::Vector3f d{Gauss(), Gauss(), Gauss()};
            d.normalize();
            Add(centre + radius * d, d);
        }
    }
    // Axis along z from zMin to zMax, no caps.
    void Cylinder(float radius, float zMin, float zMax, int count) {
        for (int i = 0; i < count; ++i) {
            const float a = 2 * std::numbers::pi_v<float> * Uniform();
            const Eigen::Vector3f d(std::cos(a), std::sin(a), 0);
            Add(Eigen::Vector3f(radius * d.x(), radius * d.y(), zMin + (zMax - zMin) * Uniform()), d);
        }
    }
    // An axis-aligned box surface from lo to hi.
    void Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, float density) {
        const Eigen::Vector3f e = hi - lo;
        const Eigen::Vector3f ex(e.x(), 0, 0), ey(0, e.y(), 0), ez(0, 0, e.z());
        Parallelogram(lo, ey, ex, density);              // bottom
        Parallelogram(lo + ez, ex, ey, density);         // top
        Parallelogram(lo, ex, ez, density);              // front
        Parallelogram(lo + ey, ez, ex, density);         // back
        Parallelogram(lo, ez, ey, density);              // left
        Parallelogram(lo + ex, ey, ez, density);         // right
    }
    // A scanned-building-like scene: ground, four walls and a gable roof.
    void Building(float density) {
        Parallelogram({-10, -10, 0}, {20, 0, 0}, {0, 20, 0}, density);  // ground
        const float w = 8, d = 6, h = 5, ridge = 3;
        Parallelogram({-w / 2, -d / 2, 0}, {w, 0, 0}, {0, 0, h}, density);
        Parallelogram({-w / 2, d / 2, 0}, {0, 0, h}, {w, 0, 0}, density);
        Parallelogram({-w / 2, -d / 2, 0}, {0, 0, h}, {0, d, 0}, density);
        Parallelogram({w / 2, -d / 2, 0}, {0, d, 0}, {0, 0, h}, density);
        Parallelogram({-w / 2, -d / 2, h}, {w, 0, 0}, {0, d / 2, ridge}, density);  // roof, south
        Parallelogram({-w / 2, d / 2, h}, {0, -d / 2, ridge}, {w, 0, 0}, density);  // roof, north
    }

    float Uniform() { return rng_.Uniform(0.f, 1.f); }
    float Gauss() { return float(rng_.Gauss()); }
    PointCloud& Cloud() { return cloud_; }

private:
    Rng rng_;
    float noise_;
    PointCloud cloud_;
};

// Angle in degrees between two directions, sign ignored.
// atan2 of |cross| and |dot| in double: acos of a float dot cannot resolve below 0.02 degrees.
inline double AngleDegrees(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    const Eigen::Vector3d u = a.cast<double>(), v = b.cast<double>();
    return std::atan2(u.cross(v).norm(), std::abs(u.dot(v))) * 180.0 / std::numbers::pi;
}

}  // namespace lucent::index::test
