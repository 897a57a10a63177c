#pragma once
// The rotation nearest a 3x3 matrix C in the sense of Procrustes: the R in SO(3) maximising
// tr(R^T C). With C = U S V^T (SVD) it is U diag(1, 1, det(U V^T)) V^T, i.e. U V^T with the
// reflection fixed: the rotation Direct Delta Mush fits to each vertex every frame (Le and
// Lewis 2019, the per-frame fit).
//
// Computed without the SVD, by Newton's method on SO(3) from a guess R. With A = C R^T,
// rotating the guess by exp([d]x) changes the objective to second order by
//   d . w - 1/2 d^T H d,   w = vee(A - A^T),  H = tr(S) I - S,  S = (A + A^T) / 2,
// so the Newton step is d = H^-1 w. Near the maximum H is positive definite (its eigenvalues
// are sums of two of C's signed singular values) and the steps converge quadratically; where
// it is not (a guess far off), the step is Mueller et al.'s (MIG 2016) w / |tr(A)|, a
// gradient step that always increases the objective for small steps; steps are capped at
// 1 radian. w = 0 is exactly the condition that R^T C is symmetric. A deformer has an
// excellent guess (the blend of the bones' rotations), so one or two steps reach rounding
// where a 3x3 SVD costs far more; tests compare it with Eigen's JacobiSVD. Deterministic: a
// fixed rule per input, no state.
#include <Eigen/LU>
#include <ccm/core/geometry_types.hpp>
#include <cmath>

namespace ccm {

struct ProcrustesRotationOptions {
  int max_iterations = 32;
  // Stop after applying a step below this (radians): Newton's error is then about its square.
  double tolerance = 1e-6;
};

// `guess` need not be normalised but must not be zero. A zero or non-finite C returns the
// normalised guess (every rotation is then as near).
[[gnu::always_inline]] inline Quat procrustes_rotation(
    const Eigen::Matrix3d& c, Quat guess, const ProcrustesRotationOptions& options = {}) {
  guess.normalize();
  const double scale = c.norm();
  if (!(scale > 0.0) || !std::isfinite(scale)) return guess;
  const Eigen::Matrix3d c_unit = c / scale;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::Matrix3d a = c_unit * guess.toRotationMatrix().transpose();
    const Vec3 w(a(2, 1) - a(1, 2), a(0, 2) - a(2, 0), a(1, 0) - a(0, 1));
    const Eigen::Matrix3d s = 0.5 * (a + a.transpose());
    const double trace = s.trace();
    const Eigen::Matrix3d h = trace * Eigen::Matrix3d::Identity() - s;
    // H's leading minors: positive exactly when H is positive definite.
    const double m1 = h(0, 0), m2 = h(0, 0) * h(1, 1) - h(0, 1) * h(1, 0);
    // Newton where H is positive definite (near the maximum); elsewhere (near a saddle of
    // tr(R^T C), or far off) a gradient step of at least 0.1 rad, so that a saddle is left,
    // and no stop there.
    const bool newton = m1 > 1e-12 && m2 > 1e-12 && h.determinant() > 1e-12;
    Vec3 step = newton ? Vec3(h.inverse() * w) : Vec3(w / (std::abs(trace) + 1e-9));
    double angle = step.norm();
    if (!(angle > 0.0)) break;
    if (!newton && angle < 0.1) step *= 0.1 / angle, angle = 0.1;
    if (angle > 1.0) step /= angle, angle = 1.0;
    Quat turn;
    if (angle > 0.1) {
      turn = Quat(Eigen::AngleAxisd(angle, step / angle));
    } else {
      // exp to second order (normalised below): it turns by the step to within angle^3 / 48,
      // which the next step corrects; the fixed point (w = 0) is the same.
      turn = Quat(1.0 - angle * angle / 8.0, 0.5 * step.x(), 0.5 * step.y(), 0.5 * step.z());
    }
    guess = turn * guess;
    guess.normalize();
    // Applied, then tested: what remains after a Newton step is about its square.
    if (newton && !(angle > options.tolerance)) break;
  }
  return guess;
}

}  // namespace ccm
