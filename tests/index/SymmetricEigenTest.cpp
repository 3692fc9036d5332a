#include "lucent/index/SymmetricEigen.h"


#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lucent/core/Random.h"

namespace lucent::index {
namespace {

Eigen::Matrix3d WithEigenvalues(const Eigen::Vector3d& values, Rng& rng) {
    const Eigen::Quaterniond rotation = Eigen::Quaterniond{rng.Gauss(), rng.Gauss(), rng.Gauss(), rng.Gauss()}.normalized();
    const Eigen::Matrix3d r = rotation.toRotationMatrix();
    return r * values.asDiagonal() * r.transpose();
}

// The reference: Eigen's iterative solver, with the eigenvector of the smallest value.
Eigen::Vector3d Reference(const Eigen::Matrix3d& a) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(a);
    return solver.eigenvectors().col(0);
}

TEST(SymmetricEigen, MatchesEigensIterativeSolverOnRandomCovariances) {
    Rng rng(1);
    const auto u = [&] { return rng.Uniform(0.0, 1.0); };
    for (int trial = 0; trial < 2000; ++trial) {
        Eigen::Vector3d values{u(), 1 + u(), 2 + u()};
        const Eigen::Matrix3d a = WithEigenvalues(values * std::pow(10.0, 6 * u() - 3), rng);
        const SymmetricEigen e = SolveSymmetricEigen(a);
        EXPECT_NEAR(std::abs(e.smallestVector.dot(Reference(a))), 1.0, 1e-9);
        EXPECT_NEAR(e.values[0] / a.norm(), Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a).eigenvalues()[0] / a.norm(), 1e-12);
    }
}

TEST(SymmetricEigen, FindsTheNormalOfNearlyPlanarCovariances) {
    Rng rng(2);
    for (double thickness : {1e-4, 1e-8, 1e-12, 0.0}) {
        for (int trial = 0; trial < 200; ++trial) {
            const Eigen::Matrix3d a = WithEigenvalues({thickness, 0.7, 1.0}, rng);
            const SymmetricEigen e = SolveSymmetricEigen(a);
            EXPECT_NEAR(std::abs(e.smallestVector.dot(Reference(a))), 1.0, 1e-9) << "thickness " << thickness;
            EXPECT_LT((a * e.smallestVector - thickness * e.smallestVector).norm(), 1e-9);
        }
    }
}

TEST(SymmetricEigen, ReturnsAnEigenvectorOfNearlyIsotropicCovariances) {
    Rng rng(3);
    for (double spread : {1e-3, 1e-7, 1e-12, 0.0}) {
        for (int trial = 0; trial < 200; ++trial) {
            const Eigen::Matrix3d a = WithEigenvalues({1.0, 1.0 + spread, 1.0 + 2 * spread}, rng);
            const SymmetricEigen e = SolveSymmetricEigen(a);
            EXPECT_NEAR(e.smallestVector.norm(), 1.0, 1e-12);
            // Any direction is nearly an eigenvector here; it must be one to rounding.
            EXPECT_LT((a * e.smallestVector - e.values[0] * e.smallestVector).norm(), 1e-9 + 4 * spread);
            EXPECT_LE(e.values[0], e.values[1]);
            EXPECT_LE(e.values[1], e.values[2]);
        }
    }
}

TEST(SymmetricEigen, GivesAPerpendicularForARankOneCovariance) {
    const Eigen::Vector3d line = Eigen::Vector3d(1, 2, 3).normalized();
    const SymmetricEigen e = SolveSymmetricEigen(line * line.transpose());
    EXPECT_NEAR(e.smallestVector.norm(), 1.0, 1e-12);
    EXPECT_NEAR(e.smallestVector.dot(line), 0.0, 1e-9);
    EXPECT_NEAR(e.values[0], 0.0, 1e-12);
}

TEST(SymmetricEigen, HandlesTheZeroMatrix) {
    const SymmetricEigen e = SolveSymmetricEigen(Eigen::Matrix3d::Zero());
    EXPECT_NEAR(e.smallestVector.norm(), 1.0, 1e-12);
    EXPECT_EQ(e.values.sum(), 0.0);
}

}  // namespace
}  // namespace lucent::index
