#pragma once
// Gaussian radial basis function interpolation (the pose-space blend of PSD). The kernel
// system is solved once; evaluation returns cardinal weights r_k(x), with r_k(centre_j) equal
// to 1 for k = j and 0 otherwise, so any per-vertex data blends as sum_k r_k(x) d_k.
#include <Eigen/Core>
#include <cstddef>

namespace ccm {

class GaussianRbfInterpolator {
 public:
  GaussianRbfInterpolator() = default;
  // One centre per column; phi(d) = exp(-d^2 / (2 width^2)). Throws InputError for a
  // non-positive width or two centres closer than 1e-9 width (the system would be singular).
  GaussianRbfInterpolator(Eigen::MatrixXd centres, double width);

  std::size_t size() const { return static_cast<std::size_t>(centres_.cols()); }
  Eigen::VectorXd weights(const Eigen::VectorXd& x) const;

 private:
  Eigen::MatrixXd centres_;
  Eigen::MatrixXd inverse_kernel_;  // K^-1, small (samples x samples)
  double width_ = 1.0;
};

}  // namespace ccm
