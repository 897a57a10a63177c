// The SVD-free Procrustes rotation DDM fits per vertex, against Eigen's JacobiSVD.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <ccm/deform/procrustes_rotation.hpp>
#include <random>

namespace ccm {
namespace {

// U diag(1, 1, det(U V^T)) V^T: the SVD's rotation with the reflection fixed.
Eigen::Matrix3d svd_rotation(const Eigen::Matrix3d& c) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(c, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  if ((u * svd.matrixV().transpose()).determinant() < 0.0) u.col(2) = -u.col(2);
  return u * svd.matrixV().transpose();
}

TEST(ProcrustesRotation, MatchesTheSvdFromARoughGuess) {
  // Near-rotations times a stretch (what DDM's Q - q p^T is: a rotation times a covariance),
  // some with a negative determinant, and a guess up to about 60 degrees off.
  std::mt19937_64 rng(28);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const Quat q = Quat(Eigen::Vector4d(unit(rng), unit(rng), unit(rng), unit(rng))).normalized();
    Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) stretch(r, c) += 0.3 * unit(rng);
    stretch = stretch * stretch.transpose();  // symmetric positive definite (almost surely)
    if (i % 5 == 0) stretch.col(2) *= -0.2;   // a reflection to fix
    const Eigen::Matrix3d c = q.toRotationMatrix() * stretch;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(c);
    const auto s = svd.singularValues();
    if (s[1] - s[2] < 1e-3 * s[0] && i % 5 == 0) continue;  // the fix is ill-posed there
    const Quat off(
        Eigen::AngleAxisd(1.0 * unit(rng), Vec3(unit(rng), unit(rng), unit(rng)).normalized()));
    const Quat r = procrustes_rotation(c, off * q);
    // With a reflection to fix, the optimum's curvature about one axis is sigma_2 - sigma_3
    // (small), Newton's system is not positive definite on the way and the gradient steps
    // converge linearly: the iteration stops after a 1e-6 step, up to 1e-5 from the optimum.
    // Otherwise Newton converges quadratically: within 1e-9 (a 1e-6 step squared, times the
    // constant of the guesses up to 1 radian off).
    const double tolerance = i % 5 == 0 ? 1e-5 : 1e-9;
    ASSERT_LT((r.toRotationMatrix() - svd_rotation(c)).norm(), tolerance) << i;
    ++checked;
  }
  EXPECT_GT(checked, 15000);
}

TEST(ProcrustesRotation, ZeroMatrixKeepsTheGuess) {
  const Quat guess(Eigen::AngleAxisd(0.7, Vec3::UnitZ()));
  EXPECT_LT(procrustes_rotation(Eigen::Matrix3d::Zero(), guess).angularDistance(guess), 1e-15);
}

}  // namespace
}  // namespace ccm
