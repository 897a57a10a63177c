#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <ccm/core/errors.hpp>
#include <ccm/deform/rbf_interpolator.hpp>
#include <cmath>

namespace ccm {

GaussianRbfInterpolator::GaussianRbfInterpolator(Eigen::MatrixXd centres, double width)
    : centres_(std::move(centres)), width_(width) {
  if (!(width_ > 0.0) || !std::isfinite(width_))
    throw InputError(fmt::format("rbf: width {} must be positive and finite", width_));
  const Eigen::Index n = centres_.cols();
  Eigen::MatrixXd kernel(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      const double d = (centres_.col(i) - centres_.col(j)).norm();
      if (i != j && d < 1e-9 * width_)
        throw InputError(fmt::format("rbf: samples {} and {} are at the same point", i, j));
      kernel(i, j) = std::exp(-d * d / (2.0 * width_ * width_));
    }
  // A Gaussian kernel on distinct centres is symmetric positive definite.
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(kernel);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
    throw InputError("rbf: kernel system is not positive definite (samples too close)");
  inverse_kernel_ = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
}

Eigen::VectorXd GaussianRbfInterpolator::weights(const Eigen::VectorXd& x) const {
  Eigen::VectorXd phi(centres_.cols());
  for (Eigen::Index i = 0; i < centres_.cols(); ++i) {
    const double d2 = (centres_.col(i) - x).squaredNorm();
    phi[i] = std::exp(-d2 / (2.0 * width_ * width_));
  }
  return inverse_kernel_ * phi;
}

}  // namespace ccm
