// The elastic reference's set-up: the volume mesh (TetGen's, keeping the surface; Mesh_3's
// with the surface embedded where TetGen refuses it) and its rest shape, the bones' rigid
// cores, and each tet vertex's stiffness for the contact penalty. No CGAL here: Mesh_3 is in
// tetrahedralise.cpp, hole caps in surface_geometry.cpp.
#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <ccm/io/mesh_topology.hpp>
#include <cmath>
#include <limits>
#include <numeric>

#include "elastic_state.hpp"
#include "surface_geometry.hpp"
#include "tetgen_mesher.hpp"

namespace ccm::validators {
namespace {

using elastic::kFree;
using elastic::Tet;

// A uniform grid of boxes for nearest-element queries (tets, surface vertices).
class BoxGrid {
 public:
  BoxGrid(const Eigen::AlignedBox3d& bounds, double cell) : origin_(bounds.min()), cell_(cell) {
    const Vec3 extent = bounds.max() - bounds.min();
    for (int k = 0; k < 3; ++k) size_[k] = std::max(1, static_cast<int>(extent[k] / cell) + 1);
    cells_.resize(static_cast<std::size_t>(size_[0]) * size_[1] * size_[2]);
  }
  void insert(const Eigen::AlignedBox3d& box, std::uint32_t item) {
    const auto lo = index(box.min()), hi = index(box.max());
    for (int x = lo[0]; x <= hi[0]; ++x)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int z = lo[2]; z <= hi[2]; ++z) cells_[flat(x, y, z)].push_back(item);
  }
  // Items in the cells within `ring` cells of p's, in a fixed order (may repeat).
  template <class Visit>
  void visit(const Vec3& p, int ring, Visit&& visit_item) const {
    const auto c = index(p);
    for (int x = std::max(0, c[0] - ring); x <= std::min(size_[0] - 1, c[0] + ring); ++x)
      for (int y = std::max(0, c[1] - ring); y <= std::min(size_[1] - 1, c[1] + ring); ++y)
        for (int z = std::max(0, c[2] - ring); z <= std::min(size_[2] - 1, c[2] + ring); ++z)
          for (const std::uint32_t item : cells_[flat(x, y, z)]) visit_item(item);
  }
  int max_ring() const { return std::max({size_[0], size_[1], size_[2]}); }

 private:
  std::array<int, 3> index(const Vec3& p) const {
    std::array<int, 3> i;
    for (int k = 0; k < 3; ++k)
      i[k] = std::clamp(static_cast<int>(std::floor((p[k] - origin_[k]) / cell_)), 0, size_[k] - 1);
    return i;
  }
  std::size_t flat(int x, int y, int z) const {
    return (static_cast<std::size_t>(x) * size_[1] + y) * size_[2] + z;
  }
  Vec3 origin_;
  double cell_;
  std::array<int, 3> size_{};
  std::vector<std::vector<std::uint32_t>> cells_;
};

Eigen::Vector4d barycentric(const std::array<Vec3, 4>& t, const Vec3& p) {
  Eigen::Matrix3d m;
  m << t[1] - t[0], t[2] - t[0], t[3] - t[0];
  const Vec3 b = m.partialPivLu().solve(p - t[0]);
  return {1.0 - b.sum(), b.x(), b.y(), b.z()};
}

}  // namespace

ElasticReference::ElasticReference(const Rig& rig, ElasticOptions options,
                                   const std::function<void()>& check_stop)
    : state_(std::make_unique<State>(rig, options)) {
  State& s = *state_;
  const Mesh& bind = rig.bind_mesh;
  validate_mesh(bind, rig.name);
  if (rig.weights.vertex_count() != bind.vertex_count())
    throw InputError(fmt::format("{}: {} weight rows for {} vertices", rig.name,
                                 rig.weights.vertex_count(), bind.vertex_count()));
  if (!(options.poisson_ratio >= 0.0 && options.poisson_ratio < 0.5))
    throw InputError(fmt::format("{}: elastic reference: Poisson ratio {} is outside [0, 0.5)",
                                 rig.name, options.poisson_ratio));
  if (!(rig.limb_radius > 0.0))
    throw InputError(fmt::format("{}: limb radius must be positive", rig.name));
  s.scale = rig.limb_radius;

  // Close an open surface with lids (no new vertices), as the validators do.
  Mesh closed = bind;
  {
    const TopologyReport topology = analyse_topology(bind);
    if (!topology.manifold)
      throw ReferenceError(
          fmt::format("{}: elastic reference: the bind mesh is non-manifold", rig.name));
    if (topology.boundary_edges > 0) {
      detail::SurfaceGeometry surface(bind.triangles, bind.vertex_count());
      surface.set_points(bind.positions);
      const std::vector<Triangle> caps = surface.hole_filling_triangles();
      closed.triangles.insert(closed.triangles.end(), caps.begin(), caps.end());
      s.warnings.add("reference_mesh_capped",
                     fmt::format("{}: the open bind mesh was capped ({} triangles) to be "
                                 "tetrahedralised",
                                 rig.name, caps.size()));
    }
  }
  // TetGen keeps the surface (its vertices are tet vertices: the skin is the tissue's own
  // boundary); a surface it refuses (one that intersects itself, say) falls back to Mesh_3,
  // which approximates it and embeds it.
  try {
    detail::TetgenOptions tetgen;
    const double edge = options.cell_size * s.scale;
    tetgen.max_volume = edge * edge * edge / (6.0 * std::sqrt(2.0));  // a regular tet's
    s.tets = detail::tetrahedralise_keeping_surface(closed, tetgen, rig.name, check_stop);
    s.surface_is_tet_boundary = true;
  } catch (const ReferenceError& e) {
    s.warnings.add(
        "reference_mesh_fallback",
        fmt::format("{}; the surface is embedded in CGAL Mesh_3 tets instead", e.what()));
    if (check_stop) check_stop();
    s.tets = detail::tetrahedralise(closed, options.cell_size * s.scale,
                                    options.facet_distance * s.scale, rig.name);
  }
  const std::size_t nt = s.tets.tets.size(), nv = s.tets.vertices.size();
  const std::vector<Vec3>& X = s.tets.vertices;

  // Rest shape per tet.
  s.rest_inverse.resize(nt);
  s.rest_volume.resize(nt);
  double largest_extent = 0.0;
  for (std::size_t t = 0; t < nt; ++t) {
    const Tet& q = s.tets.tets[t];
    Eigen::Matrix3d dm;
    dm << X[q[1]] - X[q[0]], X[q[2]] - X[q[0]], X[q[3]] - X[q[0]];
    s.rest_volume[t] = dm.determinant() / 6.0;
    if (!(s.rest_volume[t] > 0.0))
      throw ReferenceError(
          fmt::format("{}: elastic reference: Mesh_3 produced a flat tet", rig.name));
    s.rest_inverse[t] = dm.inverse();
    s.total_volume += s.rest_volume[t];
    Eigen::AlignedBox3d box;
    for (const std::uint32_t v : q) box.extend(X[v]);
    largest_extent = std::max(largest_extent, box.sizes().maxCoeff());
  }

  // Embed each surface vertex in the tet where its smallest barycentric coordinate is
  // largest: the containing tet, or the nearest one for a vertex just outside the volume.
  // Of the tets in the cells around the vertex, the first (in the grid's order) with the
  // largest coordinate. Most tets there cannot be it, and are skipped unsolved: a point at
  // distance d from a tet's box has a coordinate below -d / (3 * the box's diagonal) in that
  // tet (p = sum l_i x_i with the negative l_i summing to -N puts p within N * diameter of
  // the tet), so a tet whose bound is below a coordinate already solved for loses. The bound
  // is mathematical and the solve rounded, hence the margin; ties keep the grid's order.
  Eigen::AlignedBox3d bounds;
  for (const Vec3& p : X) bounds.extend(p);
  for (const Vec3& p : bind.positions) bounds.extend(p);
  if (!s.surface_is_tet_boundary) {
    BoxGrid grid(bounds, largest_extent);
    std::vector<Eigen::AlignedBox3d> tet_box(nt);
    std::vector<double> tet_diagonal(nt);
    for (std::size_t t = 0; t < nt; ++t) {
      for (const std::uint32_t v : s.tets.tets[t]) tet_box[t].extend(X[v]);
      tet_diagonal[t] = tet_box[t].diagonal().norm();
      grid.insert(tet_box[t], static_cast<std::uint32_t>(t));
    }
    constexpr double kRoundingMargin = 1e-7;  // far above the solve's rounding on any sane tet
    s.embedding_tet.resize(bind.vertex_count());
    s.embedding.resize(bind.vertex_count());
    std::vector<std::uint32_t> around;
    std::vector<double> bound;
    for (std::size_t v = 0; v < bind.vertex_count(); ++v) {
      const Vec3& p = bind.positions[v];
      const auto smallest_coordinate = [&](std::uint32_t t) {
        const Tet& q = s.tets.tets[t];
        return barycentric({X[q[0]], X[q[1]], X[q[2]], X[q[3]]}, p);
      };
      for (int ring = 1; ring <= grid.max_ring(); ring *= 2) {
        around.clear();
        grid.visit(p, ring, [&](std::uint32_t t) { around.push_back(t); });
        if (around.empty()) continue;
        // A coordinate to beat: the tet whose box is nearest (first of equals).
        bound.resize(around.size());
        std::size_t nearest = 0;
        for (std::size_t k = 0; k < around.size(); ++k) {
          const std::uint32_t t = around[k];
          bound[k] = -std::sqrt(tet_box[t].squaredExteriorDistance(p)) / (3.0 * tet_diagonal[t]);
          if (bound[k] > bound[nearest]) nearest = k;
        }
        const double to_beat = smallest_coordinate(around[nearest]).minCoeff();
        double best = -std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < around.size(); ++k) {
          if (bound[k] + kRoundingMargin < to_beat) continue;
          const Eigen::Vector4d b = smallest_coordinate(around[k]);
          if (b.minCoeff() > best) {
            best = b.minCoeff();
            s.embedding_tet[v] = s.tets.tets[around[k]];
            s.embedding[v] = b;
          }
        }
        break;
      }
    }
  }

  // Per tet vertex: the nearest surface vertex (its depth, and the skin weights that warm
  // start a load step).
  std::vector<double> depth(nv);
  s.nearest_surface.resize(nv);
  {
    BoxGrid grid(bounds, largest_extent);
    for (std::uint32_t v = 0; v < bind.vertex_count(); ++v)
      grid.insert(Eigen::AlignedBox3d(bind.positions[v], bind.positions[v]), v);
    for (std::size_t i = 0; i < nv; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (int ring = 1; ring <= grid.max_ring() && !std::isfinite(best); ring *= 2)
        grid.visit(X[i], ring, [&](std::uint32_t v) {
          const double d = (bind.positions[v] - X[i]).squaredNorm();
          if (d < best || (d == best && v < s.nearest_surface[i])) {
            best = d;
            s.nearest_surface[i] = v;
          }
        });
      depth[i] = std::sqrt(best);
    }
  }

  // Bone segments: head at the bone's bind origin, tail at its children's mean head or, for
  // a leaf, as far along the bone as the vertices it dominates reach.
  const Skeleton& skeleton = rig.skeleton;
  const std::size_t nb = skeleton.bone_count();
  std::vector<Vec3> head(nb), tail(nb);
  for (std::size_t b = 0; b < nb; ++b) head[b] = skeleton.world_bind()[b].translation();
  for (std::size_t b = 0; b < nb; ++b) {
    Vec3 sum = Vec3::Zero();
    int children = 0;
    for (std::size_t c = 0; c < nb; ++c)
      if (skeleton.bone(c).parent == static_cast<int>(b)) {
        sum += head[c];
        ++children;
      }
    if (children > 0) {
      tail[b] = sum / children;
      continue;
    }
    const int parent = skeleton.bone(b).parent;
    Vec3 direction = parent >= 0 ? Vec3(head[b] - head[parent]) : Vec3::Zero();
    Vec3 centroid = Vec3::Zero();
    int dominated = 0;
    for (std::uint32_t v = 0; v < bind.vertex_count(); ++v)
      if (rig.weights.dominant(v).bone == b) {
        centroid += bind.positions[v];
        ++dominated;
      }
    if (direction.norm() < 1e-12 && dominated > 0) direction = centroid / dominated - head[b];
    tail[b] = head[b];
    if (direction.norm() < 1e-12) continue;
    direction.normalize();
    double reach = 0.0;
    for (std::uint32_t v = 0; v < bind.vertex_count(); ++v)
      if (rig.weights.dominant(v).bone == b)
        reach = std::max(reach, (bind.positions[v] - head[b]).dot(direction));
    tail[b] = head[b] + reach * direction;
  }
  for (const Joint& j : rig.joints) {
    if (j.parent_bone < 0 || j.child_bone < 0 || j.parent_bone >= static_cast<int>(nb) ||
        j.child_bone >= static_cast<int>(nb))
      throw InputError(
          fmt::format("{}: joint '{}' names a bone the skeleton lacks", rig.name, j.name));
  }

  // Cores: within `core_radius` of the local radius (axis distance + depth) of a bone's
  // axis, and at least `core_stop` x the joint's bind radius along the bone from each of its
  // joints. Nothing rigid crosses a joint: the tissue there is free to bend and crease.
  s.core_bone.assign(nv, kFree);
  std::size_t core_count = 0;
  for (std::size_t i = 0; i < nv; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < nb; ++b) {
      const Vec3 segment = tail[b] - head[b];
      const double length = segment.norm();
      if (!(length > 0.0)) continue;
      const double t = std::clamp((X[i] - head[b]).dot(segment) / (length * length), 0.0, 1.0);
      const double axis_distance = (X[i] - (head[b] + t * segment)).norm();
      if (!(axis_distance < options.core_radius * (axis_distance + depth[i]))) continue;
      bool clear_of_joints = true;
      for (const Joint& j : rig.joints)
        if (j.child_bone == static_cast<int>(b) || j.parent_bone == static_cast<int>(b))
          clear_of_joints = clear_of_joints && std::abs((X[i] - j.centre).dot(segment) / length) >=
                                                   options.core_stop * j.bind_radius;
      if (!clear_of_joints) continue;
      if (axis_distance < best) {
        best = axis_distance;
        s.core_bone[i] = static_cast<std::uint32_t>(b);
      }
    }
    if (s.core_bone[i] != kFree) ++core_count;
  }
  if (core_count == 0)
    throw ReferenceError(fmt::format(
        "{}: elastic reference: no tet vertex lies in a bone's core (no bone runs inside the "
        "mesh)",
        rig.name));

  // Every connected component of tets needs a core vertex, or the system is singular.
  {
    std::vector<std::uint32_t> parent(nv);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (const Tet& q : s.tets.tets)
      for (int k = 1; k < 4; ++k) parent[find(q[k])] = find(q[0]);
    std::vector<bool> anchored(nv, false);
    for (std::uint32_t v = 0; v < nv; ++v)
      if (s.core_bone[v] != kFree) anchored[find(v)] = true;
    for (std::uint32_t v = 0; v < nv; ++v)
      if (!anchored[find(v)])
        throw ReferenceError(fmt::format(
            "{}: elastic reference: a part of the volume holds no bone (nothing places it)",
            rig.name));
  }

  // Each tet vertex's stiffness in the bind pose: at F = I the Neo-Hookean Hessian is
  // mu I + (mu + lambda) (transpose and trace terms), whose diagonal for a corner with shape
  // gradient h is about (2 mu + lambda) |h|^2 V per tet.
  s.vertex_stiffness.assign(nv, 0.0);
  for (std::size_t t = 0; t < nt; ++t) {
    const Eigen::Matrix3d& B = s.rest_inverse[t];
    const std::array<Vec3, 4> h{-(B.row(0) + B.row(1) + B.row(2)).transpose(), B.row(0).transpose(),
                                B.row(1).transpose(), B.row(2).transpose()};
    for (int k = 0; k < 4; ++k)
      s.vertex_stiffness[s.tets.tets[t][k]] +=
          (2.0 * s.material.mu + s.material.lambda) * h[k].squaredNorm() * s.rest_volume[t];
  }
  s.build_contact_sets();
}

}  // namespace ccm::validators
