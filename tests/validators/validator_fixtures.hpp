#pragma once
// Small scenes and helpers shared by the validator tests. Meshes stay small (32 x 24) so the
// whole suite runs in seconds.
#include <ccm/core/animation.hpp>
#include <ccm/core/skin_weights.hpp>
#include <ccm/deform/deformer.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>
#include <vector>

namespace ccm::testing {

inline CylinderParams small_cylinder_params() {
  CylinderParams p;
  p.rings = 32;
  p.segments = 24;
  return p;
}

inline const Scene& small_cylinder() {
  static const Scene scene = make_cylinder_scene(small_cylinder_params());
  return scene;
}

// The default cylinder (64 x 48, 3074 vertices): issue 4 states its acceptance tests on it.
// Still fast enough for a test: one validation is a few tens of milliseconds.
inline const Scene& default_cylinder() {
  static const Scene scene = make_cylinder_scene();
  return scene;
}

// A wide blend zone (as wide as the tube): the elbow folds gradually with the angle instead of
// within the first 30 degrees, for tests about how metrics grow with the bend.
inline const Scene& wide_elbow_cylinder() {
  static const Scene scene = [] {
    CylinderParams p = small_cylinder_params();
    p.blend_half_width = 0.5;
    return make_cylinder_scene(p);
  }();
  return scene;
}

// The pose rotating `bone` by `deg` degrees about `axis` (the generators' own recipe).
inline Pose rotation_pose(const Rig& rig, int bone, const Vec3& axis, double deg) {
  return rotation_sweep("test", rig.skeleton, bone, axis, {deg}).frames.front().pose;
}
inline Pose bend_pose(const Rig& rig, double deg) {
  return rotation_pose(rig, 1, Vec3::UnitZ(), deg);
}

inline std::vector<Vec3> deformed(const Deformer& d, const Rig& rig, const Pose& pose) {
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  d.deform(pose, out);
  return out;
}

// A rig with one bone and no joints around an arbitrary mesh: enough for the surface metrics.
inline Rig single_bone_rig(Mesh mesh, const std::string& name) {
  Rig rig;
  rig.name = name;
  rig.bind_mesh = std::move(mesh);
  rig.skeleton = Skeleton({Bone{"root", -1, Affine::Identity()}});
  std::vector<std::vector<Influence>> w(rig.bind_mesh.vertex_count(), {{0, 1.0}});
  rig.weights = SkinWeights::from_lists(w, 1, WeightPolicy::kStrict, name);
  rig.limb_radius = 1.0;
  return rig;
}

// `tube` plus a copy turned 90 degrees about z through x = 2 (the tube's middle): two tubes
// piercing each other's walls, one component each.
inline Mesh crossing_tubes(const Mesh& tube) {
  Mesh crossing = tube;
  const auto offset = static_cast<std::uint32_t>(tube.vertex_count());
  const Affine turn = Eigen::Translation3d(2.0, 0.0, 0.0) *
                      Eigen::AngleAxisd(M_PI / 2.0, Vec3::UnitZ()) *
                      Eigen::Translation3d(-2.0, 0.0, 0.0);
  for (const Vec3& p : tube.positions) crossing.positions.push_back(turn * p);
  for (const Triangle& t : tube.triangles)
    crossing.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  return crossing;
}

// The small cylinder's mesh with its two cap fans removed: an open tube with two holes. The
// cap centres stay as unused vertices (indices must not move).
inline Mesh open_tube(const Mesh& closed, int segments) {
  Mesh open = closed;
  open.triangles.resize(open.triangles.size() - 2 * static_cast<std::size_t>(segments));
  return open;
}

// Volume of the generator's polygonal prism: a regular `segments`-gon of circumradius
// `radius`, extruded over `length`, closed by flat fans.
inline double analytic_prism_volume(const CylinderParams& p) {
  return 0.5 * p.segments * p.radius * p.radius * std::sin(2.0 * M_PI / p.segments) * p.length;
}

// The two-bone cylinder with every weight mixed 95 / 5 with the other bone: no vertex has a
// weight >= 0.99 (what the surface ARAP anchors on). Shared with the reports tests.
inline Scene soft_weighted_cylinder(CylinderParams params) {
  Scene scene = make_cylinder_scene(params);
  std::vector<std::vector<Influence>> lists;
  for (std::uint32_t v = 0; v < scene.rig.bind_mesh.vertex_count(); ++v) {
    double w[2] = {0.0, 0.0};
    for (const Influence& i : scene.rig.weights.of(v)) w[i.bone] += i.weight;
    lists.push_back({{0, 0.95 * w[0] + 0.05 * w[1]}, {1, 0.95 * w[1] + 0.05 * w[0]}});
  }
  scene.rig.weights = SkinWeights::from_lists(lists, 2, WeightPolicy::kStrict, "soft");
  return scene;
}

}  // namespace ccm::testing
