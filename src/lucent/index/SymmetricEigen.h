#pragma once
// The eigenvector of the smallest eigenvalue of a 3x3 symmetric positive semidefinite
// matrix: the normal of a neighbourhood's covariance.
//
// Fast path: the smallest root of the characteristic cubic, starting from Newton's
// first step from 0 (for a cubic with real roots that lands left of the smallest root,
// never past it) and refined by Halley's method; then the eigenvector as the largest
// cross product of two rows of A - lambda0 I. That is accurate whenever lambda0 is
// separated from lambda1, which includes nearly planar neighbourhoods (lambda0 ~ 0). When the gap is small (nearly
// isotropic or linear neighbourhoods, where the direction is ill-defined anyway),
// Eigen's SelfAdjointEigenSolver decides: its closed form, checked by its residual,
// then its iterative QL solver. Pure function, thread-safe.
#include <Eigen/Core>

namespace lucent::index {

struct SymmetricEigen {
    Eigen::Vector3d smallestVector = Eigen::Vector3d::UnitZ();  // unit length; sign arbitrary
    // Ascending, clamped at 0. values[0] is accurate to rounding; values[1] and [2] to
    // about 1e-8 of the trace on the fast path (they only feed the curvature).
    Eigen::Vector3d values = Eigen::Vector3d::Zero();
    bool usedFallback = false;  // Eigen's solver decided
};

// covariance: symmetric (only the lower triangle is read), finite, positive semidefinite.
SymmetricEigen SolveSymmetricEigen(const Eigen::Matrix3d& covariance);

}  // namespace lucent::index
