#pragma once
// The eigenvector of the smallest eigenvalue of a 3x3 symmetric matrix: the normal of
// a neighbourhood's covariance. Closed form (Eigen's computeDirect, which shifts and
// scales the matrix and extracts eigenvectors by cross products) with a check of the
// residual; when the check fails, Eigen's iterative QL solver decides. Accurate for
// nearly planar (lambda0 ~ 0) and nearly isotropic (lambda0 ~ lambda2) matrices alike;
// in the isotropic case any unit vector is a correct answer. Pure function, thread-safe.
#include <Eigen/Core>

namespace lucent::index {

struct SymmetricEigen {
    Eigen::Vector3d smallestVector = Eigen::Vector3d::Zero();  // unit length; sign arbitrary
    Eigen::Vector3d values = Eigen::Vector3d::Zero();          // ascending, clamped at 0 below
    bool usedFallback = false;                                  // the closed form was rejected
};

// covariance: symmetric (only the lower triangle is read), finite, positive semidefinite.
SymmetricEigen SolveSymmetricEigen(const Eigen::Matrix3d& covariance);

}  // namespace lucent::index
