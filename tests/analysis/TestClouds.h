#pragma once
// Clouds for the orientation tests: the generated scenes with their exact normals, turned
// by a rotation (points and normals alike) to stand Y-up, Y-down or at a random tilt.
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lucent/core/PointCloud.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::analysis::testing {

inline PointCloud Generated(scene::SceneKind kind, std::size_t points) {
    scene::SceneOptions o;
    o.kind = kind, o.points = points, o.normals = true, o.seed = 7;
    auto cloud = scene::GenerateScene(o);
    EXPECT_TRUE(cloud) << cloud.error();
    return std::move(*cloud);
}

inline void Rotate(PointCloud& c, const Eigen::Matrix3f& r) {
    for (std::size_t i = 0; i < c.Size(); ++i) {
        const Eigen::Vector3f p = r * c.Local(i), n = r * Eigen::Vector3f(c.nx[i], c.ny[i], c.nz[i]);
        c.x[i] = p.x(), c.y[i] = p.y(), c.z[i] = p.z();
        c.nx[i] = n.x(), c.ny[i] = n.y(), c.nz[i] = n.z();
    }
}

inline double DegreesBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / 3.14159265358979323846;
}

}  // namespace lucent::analysis::testing
