#pragma once
// Private to the kernel: conversions between Assimp's single-precision types and the suite's
// double-precision ones. Kept out of the public headers so that no user of ccm_kernel sees
// Assimp.
#include <assimp/matrix4x4.h>
#include <assimp/quaternion.h>
#include <assimp/vector3.h>

#include <ccm/core/geometry_types.hpp>

namespace ccm::detail {

inline Affine to_affine(const aiMatrix4x4& m) {
  Affine a = Affine::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) a.matrix()(r, c) = static_cast<double>(m[r][c]);
  return a;
}

inline aiMatrix4x4 to_ai_matrix(const Affine& a) {
  aiMatrix4x4 m;  // identity
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m[r][c] = static_cast<ai_real>(a.matrix()(r, c));
  return m;
}

inline Vec3 to_vec3(const aiVector3D& v) {
  return {v.x, v.y, v.z};
}

inline aiVector3D to_ai_vector(const Vec3& v) {
  return {static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()), static_cast<ai_real>(v.z())};
}

inline Quat to_quat(const aiQuaternion& q) {
  return Quat(q.w, q.x, q.y, q.z);
}

inline aiQuaternion to_ai_quaternion(const Quat& q) {
  return {static_cast<ai_real>(q.w()), static_cast<ai_real>(q.x()), static_cast<ai_real>(q.y()),
          static_cast<ai_real>(q.z())};
}

}  // namespace ccm::detail
