#pragma once
// Private to validators: the compressible Neo-Hookean energy density of the elastic
// reference's tissue, its first Piola-Kirchhoff stress and its Hessian made positive
// semi-definite for Newton's method.
//
//   Psi(F) = mu / 2 (tr(F^T F) - 3) - mu ln J + lambda / 2 (ln J)^2,   J = det F
//
// (Bonet and Wood, "Nonlinear Continuum Mechanics for Finite Element Analysis", eq. 6.28).
// It is zero and stress-free at F = R, grows without bound as J -> 0 (a tet cannot invert
// on a finite energy), and has the small-strain Lame moduli mu and lambda, so the Poisson
// ratio nu gives lambda / mu = 2 nu / (1 - 2 nu).
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace ccm::validators::elastic {

using Matrix9 = Eigen::Matrix<double, 9, 9>;
using Vector9 = Eigen::Matrix<double, 9, 1>;

struct NeoHookean {
  double mu = 1.0;
  double lambda = 9.0;

  static NeoHookean from_poisson(double poisson_ratio) {
    return {1.0, 2.0 * poisson_ratio / (1.0 - 2.0 * poisson_ratio)};
  }

  // +infinity for an inverted or flat F: the line search backs off from it.
  double energy(const Eigen::Matrix3d& F) const {
    const double J = F.determinant();
    if (!(J > 0.0)) return std::numeric_limits<double>::infinity();
    const double log_j = std::log(J);
    return 0.5 * mu * (F.squaredNorm() - 3.0) - mu * log_j + 0.5 * lambda * log_j * log_j;
  }

  // P = mu F + (lambda ln J - mu) F^-T; F must have J > 0.
  Eigen::Matrix3d stress(const Eigen::Matrix3d& F) const {
    const double log_j = std::log(F.determinant());
    return mu * F + (lambda * log_j - mu) * F.inverse().transpose();
  }

  // d vec(P) / d vec(F) (column-major vec), when `project` projected onto the positive
  // semi-definite cone (negative eigenvalues clamped to zero), so that every Newton step
  // descends.
  //   dP = mu dF + (mu - lambda ln J) F^-T dF^T F^-T + lambda tr(F^-1 dF) F^-T
  Matrix9 hessian(const Eigen::Matrix3d& F, bool project) const {
    const double log_j = std::log(F.determinant());
    const Eigen::Matrix3d G = F.inverse().transpose();  // F^-T
    const Eigen::Map<const Vector9> g(G.data());
    Matrix9 h = mu * Matrix9::Identity() + lambda * g * g.transpose();
    const double c = mu - lambda * log_j;
    // (G dF^T G)_ij = sum_kl G_ik dF_lk G_lj: entry (i + 3j, l + 3k) gets G_ik G_lj.
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) h(i + 3 * j, l + 3 * k) += c * G(i, k) * G(l, j);
    if (!project) return h;
    // Most tets (stretched little, rotated freely) are already semi-definite: a pivoted
    // LDLT's pivots say so for a tenth of the eigensolver's cost. (At F = R the rotational
    // modes have eigenvalue 0 exactly, which rounding may show as a tiny negative pivot.)
    const Eigen::LDLT<Matrix9> ldlt(h);
    if (ldlt.info() == Eigen::Success && ldlt.vectorD().minCoeff() >= -1e-12 * mu) return h;
    const Eigen::SelfAdjointEigenSolver<Matrix9> eigen(h);
    const Vector9 values = eigen.eigenvalues();
    if (values.minCoeff() >= 0.0) return h;
    return eigen.eigenvectors() * values.cwiseMax(0.0).asDiagonal() *
           eigen.eigenvectors().transpose();
  }
};

}  // namespace ccm::validators::elastic
