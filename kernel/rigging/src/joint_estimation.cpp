#include <algorithm>
#include <ccm/rigging/joint_estimation.hpp>
#include <cmath>
#include <limits>

namespace ccm {
namespace {

// Distance from p to triangle abc (closest point by Voronoi regions of the triangle).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

double weight_of(const SkinWeights& w, std::size_t v, int bone) {
  for (const Influence& inf : w.of(v))
    if (static_cast<int>(inf.bone) == bone) return inf.weight;
  return 0.0;
}

}  // namespace

std::vector<Joint> estimate_joints(const Mesh& mesh, const Skeleton& skeleton,
                                   const SkinWeights& weights) {
  const std::size_t bones = skeleton.bone_count();
  std::vector<bool> influences(bones, false);
  for (const Influence& inf : weights.influences()) influences[inf.bone] = true;
  std::vector<Joint> joints;
  for (std::size_t child = 0; child < bones; ++child) {
    if (!influences[child]) continue;
    int parent = skeleton.bone(child).parent;
    while (parent >= 0 && !influences[parent]) parent = skeleton.bone(parent).parent;
    if (parent < 0) continue;
    // A joint joins skin: some triangle must carry both bones (rigid parts that merely hang
    // on a hierarchy, like the wheels of a truck, have no joint between them).
    bool joined = false;
    for (const Triangle& t : mesh.triangles) {
      bool has_parent = false, has_child = false;
      for (const auto v : t) {
        has_parent = has_parent || weight_of(weights, v, parent) > 0.0;
        has_child = has_child || weight_of(weights, v, static_cast<int>(child)) > 0.0;
      }
      if (has_parent && has_child) {
        joined = true;
        break;
      }
    }
    if (!joined) continue;
    Joint j;
    j.name = skeleton.bone(child).name;
    j.parent_bone = parent;
    j.child_bone = static_cast<int>(child);
    j.centre = skeleton.world_bind()[child].translation();
    Vec3 centroid = Vec3::Zero();
    std::size_t dominated = 0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
      if (static_cast<int>(weights.dominant(v).bone) == j.child_bone) {
        centroid += mesh.positions[v];
        ++dominated;
      }
    Vec3 axis =
        dominated ? Vec3(centroid / static_cast<double>(dominated) - j.centre) : Vec3::Zero();
    if (axis.norm() < 1e-9) axis = j.centre - skeleton.world_bind()[parent].translation();
    j.limb_axis = axis.norm() > 1e-9 ? axis.normalized() : Vec3::UnitX();

    double nearest = std::numeric_limits<double>::infinity();
    double nearest_any = nearest;
    for (const Triangle& t : mesh.triangles) {
      const double d = point_triangle_distance(j.centre, mesh.positions[t[0]], mesh.positions[t[1]],
                                               mesh.positions[t[2]]);
      nearest_any = std::min(nearest_any, d);
      bool near_joint = false;
      for (const auto v : t)
        near_joint = near_joint || weight_of(weights, v, parent) > 0.0 ||
                     weight_of(weights, v, j.child_bone) > 0.0;
      if (near_joint) nearest = std::min(nearest, d);
    }
    j.bind_radius = std::isfinite(nearest) ? nearest : nearest_any;
    double extent = 0.0;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
      if (weight_of(weights, v, parent) > 0.0 && weight_of(weights, v, j.child_bone) > 0.0)
        extent = std::max(extent, std::abs((mesh.positions[v] - j.centre).dot(j.limb_axis)));
    j.region_half_width = std::max(extent, j.bind_radius);
    joints.push_back(j);
  }
  return joints;
}

}  // namespace ccm
