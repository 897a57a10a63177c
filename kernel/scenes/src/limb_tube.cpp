#include "limb_tube.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <cmath>
#include <limits>

namespace ccm::detail {
namespace {

double smoothstep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Influences of a ring at position x: one bone away from joints, two blending within one.
std::vector<Influence> ring_influences(const LimbSpec& spec, double x, bool& rigid) {
  int bone = spec.joints.empty() ? 0 : spec.joints.front().parent_bone;
  for (const LimbJointSpec& j : spec.joints) {
    const double t = (x - (j.x - j.blend_half_width)) / (2.0 * j.blend_half_width);
    if (t <= 0.0) break;
    if (t < 1.0) {
      rigid = false;
      const double w = smoothstep(t);
      return {{static_cast<std::uint32_t>(j.parent_bone), 1.0 - w},
              {static_cast<std::uint32_t>(j.child_bone), w}};
    }
    bone = j.child_bone;
  }
  rigid = true;
  return {{static_cast<std::uint32_t>(bone), 1.0}};
}

}  // namespace

double segment_angle(int j, int segments) {
  return 2.0 * M_PI * (j + 0.5) / segments;
}

Rig build_limb_rig(const LimbSpec& spec) {
  if (spec.rings < 4) throw InputError(fmt::format("{}: rings must be >= 4", spec.name));
  if (spec.segments < 4) throw InputError(fmt::format("{}: segments must be >= 4", spec.name));
  if (spec.layout.lbs_ring_stride < 1)
    throw InputError(fmt::format("{}: lbs_ring_stride must be >= 1", spec.name));
  if (!(spec.layout.knot_min_weight > 0.5 && spec.layout.knot_min_weight <= 1.0))
    throw InputError(fmt::format("{}: knot_min_weight must be in (0.5, 1]", spec.name));
  if (spec.layout.ring_chain_reach < 0)
    throw InputError(fmt::format("{}: ring_chain_reach must be >= 0", spec.name));
  if (!(spec.length > 0.0)) throw InputError(fmt::format("{}: length must be positive", spec.name));
  for (const auto& j : spec.joints)
    if (!(j.blend_half_width > 0.0))
      throw InputError(
          fmt::format("{}: blend half width of joint '{}' must be positive", spec.name, j.name));

  const int R = spec.rings, S = spec.segments;
  const std::size_t n = static_cast<std::size_t>(R) * S + 2;
  // Triangles index vertices with 32 bits.
  if (n > std::numeric_limits<std::uint32_t>::max())
    throw InputError(
        fmt::format("{}: {} rings x {} segments = {} vertices, more than 32-bit indices address",
                    spec.name, R, S, n));
  Rig rig;
  rig.name = spec.name;
  rig.limb_radius = spec.limb_radius;
  Mesh& mesh = rig.bind_mesh;
  mesh.positions.reserve(n);
  std::vector<double> ring_x(R);
  for (int i = 0; i < R; ++i) ring_x[i] = spec.length * i / (R - 1);
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < S; ++j) {
      const Eigen::Vector2d yz = spec.section(ring_x[i], segment_angle(j, S));
      mesh.positions.emplace_back(ring_x[i], yz.x(), yz.y());
    }
  const std::uint32_t start_cap = static_cast<std::uint32_t>(R) * S;
  const std::uint32_t end_cap = start_cap + 1;
  mesh.positions.emplace_back(0.0, 0.0, 0.0);
  mesh.positions.emplace_back(spec.length, 0.0, 0.0);

  // Outward orientation: along a ring the surface runs from +z towards +y, and
  // (d/dx) x (d/dtheta) points out of the tube.
  auto vid = [S](int i, int j) { return static_cast<std::uint32_t>(i * S + (j % S)); };
  mesh.triangles.reserve(static_cast<std::size_t>(2) * (R - 1) * S + 2 * S);
  for (int i = 0; i + 1 < R; ++i)
    for (int j = 0; j < S; ++j) {
      mesh.triangles.push_back({vid(i, j), vid(i + 1, j), vid(i, j + 1)});
      mesh.triangles.push_back({vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)});
    }
  for (int j = 0; j < S; ++j) {
    mesh.triangles.push_back({start_cap, vid(0, j), vid(0, j + 1)});
    mesh.triangles.push_back({end_cap, vid(R - 1, j + 1), vid(R - 1, j)});
  }

  rig.skeleton = Skeleton(spec.bones);

  // Weights and CCM layout, ring by ring.
  std::vector<std::vector<Influence>> influences(n);
  CcmLayout& layout = rig.layout;
  layout.kind.assign(n, ClusterKind::kFree);
  layout.procedural_weight.assign(n, 0.0);
  std::vector<bool> rigid(R);
  // KnotRule::kRigid: LBS is right where one bone all but owns the ring.
  std::vector<bool> knot_eligible(R);
  for (int i = 0; i < R; ++i) {
    bool r = false;
    const auto inf = ring_influences(spec, ring_x[i], r);
    rigid[i] = r;
    double largest = 0.0;
    for (const Influence& f : inf) largest = std::max(largest, f.weight);
    knot_eligible[i] = largest >= spec.layout.knot_min_weight;
    for (int j = 0; j < S; ++j) influences[vid(i, j)] = inf;
  }
  // Knot rings inside a blend zone keep the same stride but are placed symmetrically about
  // the joint, with the two rings that straddle it left free: the splines then bridge the
  // joint between knots one stride apart instead of the whole zone, and the rings nearest
  // the joint (where LBS collapses most) are the ones the splines place.
  std::vector<int> ring_below_joint;
  for (const LimbJointSpec& j : spec.joints) {
    int below = 0;
    for (int i = 0; i < R; ++i)
      if (ring_x[i] <= j.x) below = i;
    ring_below_joint.push_back(std::clamp(below, 0, R - 2));
  }
  const int stride = spec.layout.lbs_ring_stride;
  const auto interior_knot_ring = [&](int i) {
    for (std::size_t k = 0; k < spec.joints.size(); ++k) {
      if (std::abs(ring_x[i] - spec.joints[k].x) >= spec.joints[k].blend_half_width) continue;
      const int below = ring_below_joint[k], above = below + 1;
      if (i < below) return (below - i) % stride == 1 % stride;
      if (i > above) return (i - above) % stride == 1 % stride;
      return false;
    }
    return false;
  };
  for (int i = 0; i < R; ++i) {
    bool knot_ring = false;
    if (spec.layout.knot_rule == KnotRule::kBlendRings) {
      const bool next_to_blend = (i > 0 && !rigid[i - 1]) || (i + 1 < R && !rigid[i + 1]);
      knot_ring = rigid[i] ? (i == 0 || i == R - 1 || i % stride == 0 || next_to_blend)
                           : interior_knot_ring(i);
    } else {
      // The ring next to a free region is a knot, so the splines start where LBS stops
      // being right; every ring between the two is free.
      const bool next_to_free =
          (i > 0 && !knot_eligible[i - 1]) || (i + 1 < R && !knot_eligible[i + 1]);
      knot_ring = knot_eligible[i] && (i == 0 || i == R - 1 || i % stride == 0 || next_to_free);
    }
    if (!knot_ring) continue;
    for (int j = 0; j < S; ++j) layout.kind[vid(i, j)] = ClusterKind::kLbs;
  }
  // Biceps: a smooth bump in x and in angle, so the bulge has no edge.
  if (spec.biceps_x1 > spec.biceps_x0 && spec.biceps_half_angle > 0.0) {
    for (int i = 0; i < R; ++i) {
      if (!rigid[i] || ring_x[i] < spec.biceps_x0 || ring_x[i] > spec.biceps_x1) continue;
      const double tx = (ring_x[i] - spec.biceps_x0) / (spec.biceps_x1 - spec.biceps_x0);
      for (int j = 0; j < S; ++j) {
        const double off = std::abs(segment_angle(j, S) - M_PI / 2.0);
        if (off >= spec.biceps_half_angle) continue;
        const double profile =
            std::sin(M_PI * tx) * std::cos(0.5 * M_PI * off / spec.biceps_half_angle);
        layout.kind[vid(i, j)] = ClusterKind::kProcedural;
        layout.procedural_weight[vid(i, j)] = profile * profile;
      }
    }
    layout.procedural_joint = 0;
  }
  // The inner-elbow sample cluster: the 2 x 2 vertices nearest the first joint's inner side.
  int sample_ring = -1, sample_segment = -1;
  if (!spec.joints.empty() && spec.layout.sample_cluster) {
    const double jx = spec.joints.front().x;
    int ring_below = 0;
    for (int i = 0; i < R; ++i)
      if (ring_x[i] <= jx) ring_below = i;
    ring_below = std::clamp(ring_below, 0, R - 2);
    const int seg_below = S / 4 - (S % 4 == 0 ? 1 : 0);
    for (int di = 0; di < 2; ++di)
      for (int dj = 0; dj < 2; ++dj)
        layout.kind[vid(ring_below + di, seg_below + dj)] = ClusterKind::kSample;
    sample_ring = ring_below;
    sample_segment = seg_below;
  }
  layout.kind[start_cap] = ClusterKind::kLbs;
  layout.kind[end_cap] = ClusterKind::kLbs;
  influences[start_cap] = influences[vid(0, 0)];
  influences[end_cap] = influences[vid(R - 1, 0)];
  for (int j = 0; j < S; ++j) {
    SplineChain chain;
    chain.vertices.reserve(R);
    for (int i = 0; i < R; ++i) chain.vertices.push_back(vid(i, j));
    layout.chains.push_back(std::move(chain));
  }
  // Chains round the two sample rings: from a free vertex `reach` segments beyond the sample
  // on one side, through the two sample vertices, to the same on the other side, with one
  // more vertex outside each end for the end tangents. Their ends are derived knots (placed
  // by the column chains first): the joint ring has no cluster vertex but the sample.
  const int reach = std::min(spec.layout.ring_chain_reach, (S - 4) / 2);
  if (sample_ring >= 0 && reach > 0) {
    for (int di = 0; di < 2; ++di) {
      SplineChain chain;
      chain.derived_end_knots = 2;
      for (int j = sample_segment - reach - 1; j <= sample_segment + 1 + reach + 1; ++j)
        chain.vertices.push_back(vid(sample_ring + di, (j + 2 * S) % S));
      layout.chains.push_back(std::move(chain));
    }
  }
  rig.weights =
      SkinWeights::from_lists(influences, spec.bones.size(), WeightPolicy::kStrict, spec.name);
  for (const LimbJointSpec& j : spec.joints) {
    Joint joint;
    joint.name = j.name;
    joint.parent_bone = j.parent_bone;
    joint.child_bone = j.child_bone;
    joint.centre = Vec3(j.x, 0.0, 0.0);
    joint.limb_axis = Vec3::UnitX();
    joint.bind_radius = j.bind_radius;
    joint.region_half_width = j.blend_half_width;
    rig.joints.push_back(joint);
  }
  validate_rig(rig);
  return rig;
}

}  // namespace ccm::detail
