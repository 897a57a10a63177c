#pragma once
// Small linear-algebra vocabulary shared by the whole suite. Double precision throughout:
// the tests compare bind poses to 1e-6 and volumes to 1e-9, which float cannot carry.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace ccm {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;
using Affine = Eigen::Affine3d;
// A rigid or affine bone transform stored as its top 3x4 block (no projective row).
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Triangle = std::array<std::uint32_t, 3>;

}  // namespace ccm
