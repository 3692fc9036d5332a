#include "lucent/index/SymmetricEigen.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

namespace lucent::index {
namespace {

SymmetricEigen SolveWithEigen(const Eigen::Matrix3d& a) {
    SymmetricEigen result;
    result.usedFallback = true;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(a);
    Eigen::Vector3d v = solver.eigenvectors().col(0);
    const double scale = a.cwiseAbs().maxCoeff();
    const double residual = (a * v - solver.eigenvalues()[0] * v).norm();
    if (!v.allFinite() || std::abs(v.norm() - 1) > 1e-9 || residual > 1e-9 * scale) {
        solver.compute(a);
        v = solver.eigenvectors().col(0);
    }
    result.smallestVector = v.normalized();
    result.values = solver.eigenvalues().cwiseMax(0.0);
    return result;
}

}  // namespace

SymmetricEigen SolveSymmetricEigen(const Eigen::Matrix3d& covariance) {
    const Eigen::Matrix3d raw = covariance.selfadjointView<Eigen::Lower>();
    const double trace = raw.trace();
    SymmetricEigen result;
    if (!(trace > 0)) return result;  // zero matrix: every direction is an eigenvector
    const Eigen::Matrix3d a = raw / trace;  // eigenvalues now sum to 1

    // f(l) = det(l I - A) = l^3 - c2 l^2 + c1 l - c0, with c2 = 1.
    const double c1 = a(0, 0) * a(1, 1) - a(1, 0) * a(1, 0) + a(0, 0) * a(2, 2) - a(2, 0) * a(2, 0) +
                      a(1, 1) * a(2, 2) - a(2, 1) * a(2, 1);
    const double c0 = a.determinant();
    double lambda0 = 0;
    for (int iteration = 0; iteration < 100; ++iteration) {
        const double f = ((lambda0 - 1) * lambda0 + c1) * lambda0 - c0;
        const double slope = (3 * lambda0 - 2) * lambda0 + c1;
        if (!(slope > 0)) break;  // a multiple root, or rounding past it
        const double step = f / slope;
        lambda0 -= step;
        if (std::abs(step) <= 1e-16) break;
    }

    const Eigen::Matrix3d m = a - lambda0 * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d c01 = m.row(0).cross(m.row(1)), c02 = m.row(0).cross(m.row(2)), c12 = m.row(1).cross(m.row(2));
    const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
    const double best = std::max({n01, n02, n12});
    // |cross| ~ (lambda1 - lambda0)(lambda2 - lambda0): a small gap makes it small and
    // rounding in lambda0 large relative to it.
    if (!(best > 1e-12) || !std::isfinite(lambda0)) return SolveWithEigen(raw);
    const Eigen::Vector3d v = best == n01 ? c01 : best == n02 ? c02 : c12;
    result.smallestVector = v / std::sqrt(best);

    // The other two from their sum and product: l1 + l2 = 1 - l0, l1 l2 = c1 - l0 (l1 + l2).
    const double sum = 1 - lambda0, product = c1 - lambda0 * sum;
    const double root = std::sqrt(std::max(0.0, sum * sum - 4 * product));
    result.values = Eigen::Vector3d(lambda0, 0.5 * (sum - root), 0.5 * (sum + root)).cwiseMax(0.0) * trace;
    return result;
}

}  // namespace lucent::index
