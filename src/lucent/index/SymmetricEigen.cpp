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
    // Plain doubles: this runs once per point, and Eigen's temporaries cost here.
    const double trace = covariance(0, 0) + covariance(1, 1) + covariance(2, 2);
    SymmetricEigen result;
    if (!(trace > 0)) return result;  // zero matrix: every direction is an eigenvector
    const double inv = 1 / trace;     // scaled so that the eigenvalues sum to 1
    const double a00 = covariance(0, 0) * inv, a11 = covariance(1, 1) * inv, a22 = covariance(2, 2) * inv;
    const double a10 = covariance(1, 0) * inv, a20 = covariance(2, 0) * inv, a21 = covariance(2, 1) * inv;

    // f(l) = det(l I - A) = l^3 - l^2 + c1 l - c0.
    const double c1 = a00 * a11 - a10 * a10 + a00 * a22 - a20 * a20 + a11 * a22 - a21 * a21;
    const double c0 = a00 * (a11 * a22 - a21 * a21) - a10 * (a10 * a22 - a21 * a20) + a20 * (a10 * a21 - a11 * a20);
    // Newton's first step from 0 is c0 / c1, still left of the smallest root; Halley's
    // steps (cubic convergence) finish in one or two more.
    double lambda0 = c1 > 0 ? c0 / c1 : 0;
    for (int iteration = 0; iteration < 16; ++iteration) {
        const double f = ((lambda0 - 1) * lambda0 + c1) * lambda0 - c0;
        const double slope = (3 * lambda0 - 2) * lambda0 + c1;
        const double curve = 6 * lambda0 - 2;
        const double denominator = 2 * slope * slope - f * curve;
        if (!(slope > 0) || !(denominator > 0)) break;  // a multiple root, or rounding past it
        const double step = 2 * f * slope / denominator;
        lambda0 -= step;
        if (std::abs(step) <= 1e-16) break;
    }

    // Rows of A - lambda0 I; the normal is perpendicular to all of them.
    const double m00 = a00 - lambda0, m11 = a11 - lambda0, m22 = a22 - lambda0;
    const Eigen::Vector3d r0(m00, a10, a20), r1(a10, m11, a21), r2(a20, a21, m22);
    const Eigen::Vector3d c01 = r0.cross(r1), c02 = r0.cross(r2), c12 = r1.cross(r2);
    const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
    const double best = std::max({n01, n02, n12});
    // |cross| ~ (lambda1 - lambda0)(lambda2 - lambda0): a small gap makes it small and
    // rounding in lambda0 large relative to it.
    if (!(best > 1e-12) || !std::isfinite(lambda0))
        return SolveWithEigen(covariance.selfadjointView<Eigen::Lower>());
    const Eigen::Vector3d& v = best == n01 ? c01 : best == n02 ? c02 : c12;
    result.smallestVector = v / std::sqrt(best);

    // The other two from their sum and product: l1 + l2 = 1 - l0, l1 l2 = c1 - l0 (l1 + l2).
    const double sum = 1 - lambda0, product = c1 - lambda0 * sum;
    const double root = std::sqrt(std::max(0.0, sum * sum - 4 * product));
    result.values = Eigen::Vector3d(lambda0, 0.5 * (sum - root), 0.5 * (sum + root)).cwiseMax(0.0) * trace;
    return result;
}

}  // namespace lucent::index
