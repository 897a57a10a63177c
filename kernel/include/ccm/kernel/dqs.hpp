#pragma once
// Dual Quaternion Skinning (Kavan et al. 2007): blend the bones' unit dual quaternions with
// sign alignment to the first influence, normalise, apply.
#include <ccm/kernel/deformer.hpp>
#include <ccm/kernel/dual_quaternion.hpp>
#include <cmath>
#include <vector>

namespace ccm {

class DualQuaternionSkinning final : public Deformer {
 public:
  explicit DualQuaternionSkinning(const Rig& rig);
  std::string_view name() const override { return "dqs"; }
  void deform(const Pose& pose, std::span<Vec3> out) const override;
  double bytes_per_vertex() const override;

  // The blended, normalised dual quaternion of one vertex (CCM uses it as a limb frame).
  // Inline, no temporary arrays: the per-vertex hot loop of DQS and of CCM's free vertices.
  [[gnu::always_inline]] static inline DualQuaternion blended(
      std::span<const Influence> influences, std::span<const DualQuaternion> bones) {
    const DualQuaternion& first = bones[influences[0].bone];
    DualQuaternion b;
    b.real = influences[0].weight * first.real;
    b.dual = influences[0].weight * first.dual;
    for (std::size_t k = 1; k < influences.size(); ++k) {
      const DualQuaternion& q = bones[influences[k].bone];
      const double w = q.real.dot(first.real) < 0.0 ? -influences[k].weight : influences[k].weight;
      b.real += w * q.real;
      b.dual += w * q.dual;
    }
    const double inv = 1.0 / b.real.norm();
    b.real *= inv;
    b.dual *= inv;
    return b;
  }
  static std::vector<DualQuaternion> bone_dual_quaternions(std::span<const Mat34> skinning);

  // A blended DQS transform as its unit rotation quaternion (r0; r1, r2, r3) and its
  // translation: what blended(...) gives, in the form transform(...) applies.
  struct Frame {
    double r0 = 1.0, r1 = 0.0, r2 = 0.0, r3 = 0.0;
    double tx = 0.0, ty = 0.0, tz = 0.0;
    // DualQuaternion::transform with rv = (r1, r2, r3).
    [[gnu::always_inline]] Vec3 apply(const Vec3& p) const {
      const double px = p[0], py = p[1], pz = p[2];
      const double ax = (r2 * pz - r3 * py) + r0 * px;
      const double ay = (r3 * px - r1 * pz) + r0 * py;
      const double az = (r1 * py - r2 * px) + r0 * pz;
      const double rx = px + 2.0 * (r2 * az - r3 * ay);
      const double ry = py + 2.0 * (r3 * ax - r1 * az);
      const double rz = pz + 2.0 * (r1 * ay - r2 * ax);
      return {rx + tx, ry + ty, rz + tz};
    }
  };

  // blended(influences, bones) as a Frame, and skin_point = blended(...).transform(p), in
  // plain doubles, every operation in the order the Eigen expressions of blended() and
  // transform() perform it (their 4-vector dot and norm sum lanes 0 + 2 and 1 + 3 first, as
  // Eigen's packet reduction does), so the bits are the same (tested against them). Written
  // out because GCC compiled the Eigen version through the stack, with store-forwarding
  // stalls on every 3-vector taken out of a 4-vector; this is the per-vertex hot loop of DQS
  // and of CCM's free vertices.
  [[gnu::always_inline]] static inline Frame blended_frame(std::span<const Influence> influences,
                                                           const DualQuaternion* bones) {
    const Influence* it = influences.data();
    const Influence* const end = it + influences.size();
    const double* f = bones[it->bone].real.data();
    const double* fd = bones[it->bone].dual.data();
    const double w0 = it->weight;
    double r0 = w0 * f[0], r1 = w0 * f[1], r2 = w0 * f[2], r3 = w0 * f[3];
    double d0 = w0 * fd[0], d1 = w0 * fd[1], d2 = w0 * fd[2], d3 = w0 * fd[3];
    for (++it; it != end; ++it) {
      const double* q = bones[it->bone].real.data();
      const double* qd = bones[it->bone].dual.data();
      const double dot = (q[0] * f[0] + q[2] * f[2]) + (q[1] * f[1] + q[3] * f[3]);
      const double w = dot < 0.0 ? -it->weight : it->weight;
      r0 = r0 + w * q[0], r1 = r1 + w * q[1], r2 = r2 + w * q[2], r3 = r3 + w * q[3];
      d0 = d0 + w * qd[0], d1 = d1 + w * qd[1], d2 = d2 + w * qd[2], d3 = d3 + w * qd[3];
    }
    const double inv = 1.0 / std::sqrt((r0 * r0 + r2 * r2) + (r1 * r1 + r3 * r3));
    r0 *= inv, r1 *= inv, r2 *= inv, r3 *= inv;
    d0 *= inv, d1 *= inv, d2 *= inv, d3 *= inv;
    // transform()'s translation 2 (r0 dv - d0 rv + rv x dv).
    Frame frame;
    frame.r0 = r0, frame.r1 = r1, frame.r2 = r2, frame.r3 = r3;
    frame.tx = 2.0 * ((r0 * d1 - d0 * r1) + (r2 * d3 - r3 * d2));
    frame.ty = 2.0 * ((r0 * d2 - d0 * r2) + (r3 * d1 - r1 * d3));
    frame.tz = 2.0 * ((r0 * d3 - d0 * r3) + (r1 * d2 - r2 * d1));
    return frame;
  }
  [[gnu::always_inline]] static inline Vec3 skin_point(std::span<const Influence> influences,
                                                       const DualQuaternion* bones, const Vec3& p) {
    return blended_frame(influences, bones).apply(p);
  }

 private:
  const Rig& rig_;
};

}  // namespace ccm
