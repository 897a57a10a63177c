#pragma once
// The rotation nearest a 3x3 matrix C in the sense of Procrustes: the R in SO(3) maximising
// tr(R^T C). With C = U S V^T (SVD) it is U diag(1, 1, det(U V^T)) V^T, i.e. U V^T with the
// reflection fixed: the rotation Direct Delta Mush fits to each vertex every frame (Le and
// Lewis 2019, the runtime of sec. 3).
//
// Computed without the SVD, by the iteration of Mueller, Bender, Chentanez and Macklin ("A
// Robust Method to Extract the Rotational Part of Deformations", MIG 2016): starting from a
// guess R, rotate it about omega = sum_c r_c x c_c / |sum_c r_c . c_c| until omega vanishes,
// i.e. until R^T C is symmetric, the optimality condition of tr(R^T C) on SO(3). A deformer
// has an excellent guess (the blend of the bones' rotations), so two or three steps reach
// rounding where a 3x3 SVD costs about ten times as much; tests compare it with Eigen's
// JacobiSVD. Deterministic: a fixed rule per input, no state.
#include <ccm/core/geometry_types.hpp>
#include <cmath>

namespace ccm {

struct ProcrustesRotationOptions {
  int max_iterations = 24;
  double tolerance = 1e-13;  // stop when |omega| (radians, C scaled to unit norm) is below
};

// `guess` need not be normalised but must not be zero. A zero or non-finite C returns the
// normalised guess (every rotation is then as near).
[[gnu::always_inline]] inline Quat procrustes_rotation(const Eigen::Matrix3d& c, Quat guess,
                                                       const ProcrustesRotationOptions& options = {}) {
  guess.normalize();
  const double scale = c.norm();
  if (!(scale > 0.0) || !std::isfinite(scale)) return guess;
  const Eigen::Matrix3d a = c / scale;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::Matrix3d r = guess.toRotationMatrix();
    const Vec3 numerator =
        r.col(0).cross(a.col(0)) + r.col(1).cross(a.col(1)) + r.col(2).cross(a.col(2));
    const double trace = r.col(0).dot(a.col(0)) + r.col(1).dot(a.col(1)) + r.col(2).dot(a.col(2));
    const Vec3 omega = numerator / (std::abs(trace) + 1e-9);
    const double angle = omega.norm();
    if (!(angle > options.tolerance)) break;
    // Rotate the guess by omega: exactly (one sin, one cos) for large steps, to first order
    // (then normalised) for small ones, where the difference is below the step's own error.
    Quat step;
    if (angle > 1e-2) {
      step = Quat(Eigen::AngleAxisd(angle, omega / angle));
    } else {
      step = Quat(1.0, 0.5 * omega.x(), 0.5 * omega.y(), 0.5 * omega.z());
    }
    guess = step * guess;
    guess.normalize();
  }
  return guess;
}

}  // namespace ccm
