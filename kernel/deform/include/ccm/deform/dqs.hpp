#pragma once
// Dual Quaternion Skinning (Kavan et al. 2007): blend the bones' unit dual quaternions with
// sign alignment to the first influence, normalise, apply.
#include <ccm/deform/deformer.hpp>
#include <ccm/deform/dual_quaternion.hpp>
#include <cmath>
#include <vector>

namespace ccm {

class DualQuaternionSkinning final : public Deformer {
 public:
  explicit DualQuaternionSkinning(const Rig& rig);
  std::string_view name() const override { return "dqs"; }
  double bytes_per_vertex() const override;

  // The aligned sum of one vertex's bones (DualQuaternionBlend), not normalised.
  [[gnu::always_inline]] static inline DualQuaternionBlend aligned_sum(
      std::span<const Influence> influences, const DualQuaternion* bones) {
    const Influence* inf = influences.data();
    return DualQuaternionBlend::aligned_sum(
        influences.size(),
        [&](std::size_t k) -> const DualQuaternion& { return bones[inf[k].bone]; },
        [&](std::size_t k) { return inf[k].weight; });
  }
  // The blended, normalised dual quaternion of one vertex.
  [[gnu::always_inline]] static inline DualQuaternionBlend blend(
      std::span<const Influence> influences, const DualQuaternion* bones) {
    DualQuaternionBlend b = aligned_sum(influences, bones);
    b.normalise();
    return b;
  }
  static DualQuaternion blended(std::span<const Influence> influences,
                                std::span<const DualQuaternion> bones) {
    return blend(influences, bones.data()).to_dual_quaternion();
  }
  static std::vector<DualQuaternion> bone_dual_quaternions(std::span<const Mat34> skinning);

  // A blended DQS transform as its unit rotation quaternion (r0; r1, r2, r3) and its
  // translation: what blended(...) gives, in the form transform(...) applies.
  struct Frame {
    double r0 = 1.0, r1 = 0.0, r2 = 0.0, r3 = 0.0;
    double tx = 0.0, ty = 0.0, tz = 0.0;
    // The rotation alone: p + 2 rv x (rv x p + r0 p), with rv = (r1, r2, r3), in
    // DualQuaternion::transform's order.
    [[gnu::always_inline]] Vec3 rotate(const Vec3& p) const { return rotate(r1, r2, r3, p); }
    // The inverse rotation (the conjugate quaternion: rv negated).
    [[gnu::always_inline]] Vec3 unrotate(const Vec3& p) const { return rotate(-r1, -r2, -r3, p); }
    // DualQuaternion::transform.
    [[gnu::always_inline]] Vec3 apply(const Vec3& p) const {
      Vec3 r;
      apply(p[0], p[1], p[2], r[0], r[1], r[2]);
      return r;
    }
    // The same on coordinates, the form a loop over many points vectorises (CCM's free
    // vertices): the same operations, so the same bits.
    [[gnu::always_inline]] void apply(double px, double py, double pz, double& x, double& y,
                                      double& z) const {
      rotate(r1, r2, r3, px, py, pz, x, y, z);
      x += tx, y += ty, z += tz;
    }
    // The inverse transform: the inverse rotation of p minus the translation.
    [[gnu::always_inline]] Vec3 unapply(const Vec3& p) const {
      return unrotate(Vec3(p[0] - tx, p[1] - ty, p[2] - tz));
    }

   private:
    [[gnu::always_inline]] Vec3 rotate(double v1, double v2, double v3, const Vec3& p) const {
      Vec3 r;
      rotate(v1, v2, v3, p[0], p[1], p[2], r[0], r[1], r[2]);
      return r;
    }
    [[gnu::always_inline]] void rotate(double v1, double v2, double v3, double px, double py,
                                       double pz, double& x, double& y, double& z) const {
      const double ax = (v2 * pz - v3 * py) + r0 * px;
      const double ay = (v3 * px - v1 * pz) + r0 * py;
      const double az = (v1 * py - v2 * px) + r0 * pz;
      x = px + 2.0 * (v2 * az - v3 * ay);
      y = py + 2.0 * (v3 * ax - v1 * az);
      z = pz + 2.0 * (v1 * ay - v2 * ax);
    }
  };

  // blend(influences, bones) as a Frame (the translation in transform()'s order), and
  // skin_point = blended(...).transform(p), with the same bits (tested against them).
  [[gnu::always_inline]] static inline Frame blended_frame(std::span<const Influence> influences,
                                                           const DualQuaternion* bones) {
    const DualQuaternionBlend b = blend(influences, bones);
    // transform()'s translation 2 (r0 dv - d0 rv + rv x dv).
    Frame frame;
    frame.r0 = b.r0, frame.r1 = b.r1, frame.r2 = b.r2, frame.r3 = b.r3;
    frame.tx = 2.0 * ((b.r0 * b.d1 - b.d0 * b.r1) + (b.r2 * b.d3 - b.r3 * b.d2));
    frame.ty = 2.0 * ((b.r0 * b.d2 - b.d0 * b.r2) + (b.r3 * b.d1 - b.r1 * b.d3));
    frame.tz = 2.0 * ((b.r0 * b.d3 - b.d0 * b.r3) + (b.r1 * b.d2 - b.r2 * b.d1));
    return frame;
  }
  [[gnu::always_inline]] static inline Vec3 skin_point(std::span<const Influence> influences,
                                                       const DualQuaternion* bones, const Vec3& p) {
    return blended_frame(influences, bones).apply(p);
  }

 private:
  void deform_frame(const FrameInputs& frame, std::span<Vec3> out) const override;
};

}  // namespace ccm
