#include "lucent/index/SymmetricEigen.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace lucent::index {

SymmetricEigen SolveSymmetricEigen(const Eigen::Matrix3d& covariance) {
    const Eigen::Matrix3d a = covariance.selfadjointView<Eigen::Lower>();
    SymmetricEigen result;
    const double scale = a.cwiseAbs().maxCoeff();
    if (!(scale > 0)) {  // zero matrix: every direction is an eigenvector
        result.smallestVector = Eigen::Vector3d::UnitZ();
        return result;
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(a);
    Eigen::Vector3d v = solver.eigenvectors().col(0);
    // The closed form loses accuracy when the roots nearly coincide in a way its
    // kernel extraction does not catch; a residual far above double rounding means that.
    const double residual = (a * v - solver.eigenvalues()[0] * v).norm();
    if (!v.allFinite() || std::abs(v.norm() - 1) > 1e-9 || residual > 1e-9 * scale) {
        solver.compute(a);
        v = solver.eigenvectors().col(0);
        result.usedFallback = true;
    }
    result.smallestVector = v.normalized();
    result.values = solver.eigenvalues().cwiseMax(0.0);
    return result;
}

}  // namespace lucent::index
