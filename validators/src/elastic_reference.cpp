// ElasticReference: set-up (volume mesh, embedding, cores, contact sets, factorisation) and
// the projective-dynamics solve. No CGAL here: Mesh_3 is in tetrahedralise.cpp, hole caps
// in surface_geometry.cpp.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <Eigen/SVD>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <ccm/kernel/lbs.hpp>
#include <ccm/kernel/mesh_topology.hpp>
#include <ccm/validators/elastic_reference.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "surface_geometry.hpp"
#include "tetrahedralise.hpp"

namespace ccm::validators {
namespace {

using Tet = std::array<std::uint32_t, 4>;
using SparseMatrix = Eigen::SparseMatrix<double>;
constexpr std::uint32_t kFree = 0xffffffffu;
constexpr std::size_t kHistory = 5;  // Anderson acceleration: iterates remembered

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

// The nearest matrix with det = 1 to diag(s) (Frobenius): Gauss-Newton on the constraint
// s0 s1 s2 = 1, as the volume constraint of projective dynamics.
Vec3 project_volume(const Vec3& s) {
  Vec3 d = Vec3::Zero();
  for (int it = 0; it < 20; ++it) {
    const Vec3 x = s + d;
    const double f = x[0] * x[1] * x[2] - 1.0;
    const Vec3 g(x[1] * x[2], x[0] * x[2], x[0] * x[1]);
    const double gg = g.squaredNorm();
    if (gg < 1e-300) break;
    const Vec3 next = (g.dot(d) - f) / gg * g;
    const bool done = (next - d).squaredNorm() < 1e-28;
    d = next;
    if (done) break;
  }
  return s + d;
}

double rotation_angle_deg(const Affine& a, const Affine& b) {
  const Eigen::Matrix3d ra = a.rotation(), rb = b.rotation();
  return Eigen::AngleAxisd(ra.transpose() * rb).angle() * 180.0 / M_PI;
}

// The pose a fraction t of the way from `from` to `to`: rotations slerped, translations and
// scale/shear interpolated linearly.
Pose interpolate(const Pose& from, const Pose& to, double t) {
  Pose out = to;
  for (std::size_t i = 0; i < to.local.size(); ++i) {
    Eigen::Matrix3d ra, sa, rb, sb;
    from.local[i].computeRotationScaling(&ra, &sa);
    to.local[i].computeRotationScaling(&rb, &sb);
    const Quat q = Quat(ra).slerp(t, Quat(rb));
    Affine a = Affine::Identity();
    a.linear() = q.toRotationMatrix() * (sa + t * (sb - sa));
    a.translation() =
        from.local[i].translation() + t * (to.local[i].translation() - from.local[i].translation());
    out.local[i] = a;
  }
  return out;
}

struct ContactJoint {
  int parent_bone = -1, child_bone = -1;
  Vec3 centre = Vec3::Zero();
  Vec3 axis = Vec3::UnitX();
  std::vector<std::uint32_t> tet_vertices;  // free tet vertices it constrains
  std::vector<double> tet_side;             // +1 child side, -1 parent side
  std::vector<std::uint32_t> surface_vertices;
  std::vector<double> surface_side;
};

// A joint's bisector plane in a pose: unit normal pointing to the child side, and a point.
struct Plane {
  Vec3 normal;
  Vec3 point;
  bool active = false;
};

}  // namespace

struct ElasticReference::State {
  const Rig& rig;
  ElasticOptions options;
  WarningLog warnings;
  detail::TetMesh tets;
  std::vector<Eigen::Matrix3d> rest_inverse;  // D_m^-1 per tet
  std::vector<double> rest_volume;
  std::vector<std::uint32_t> core_bone;   // per tet vertex: its bone, or kFree
  std::vector<std::uint32_t> free_index;  // per tet vertex: its unknown, or kFree
  std::vector<std::uint32_t> free_vertices, core_vertices;
  std::vector<std::uint32_t> nearest_surface;  // per tet vertex, for its skin weights
  std::vector<Tet> embedding_tet;              // per surface vertex
  std::vector<Eigen::Vector4d> embedding;      // barycentric coordinates
  SparseMatrix gradient;                       // 3 rows per tet (F^T = G X), columns: tet vertices
  SparseMatrix gradient_t_free;                // (G^T W) restricted to free rows
  SparseMatrix coupling;                       // A_fc: free rows, core columns
  Eigen::SimplicialLDLT<SparseMatrix> solver;
  std::vector<double> tet_weight;  // V_t (1 + volume_weight)
  std::vector<ContactJoint> contacts;
  // Contact in the global step: per free unknown, the weight of its pull towards its
  // contact-feasible position (0 for a vertex no contact plane constrains).
  Eigen::VectorXd contact_weight;
  double scale = 1.0;  // limb radius

  State(const Rig& r, ElasticOptions o) : rig(r), options(o) {}

  std::vector<Plane> planes(std::span<const Mat34> skinning) const;
  // The rigid placement of every core: one per bone, then one per joint (half way).
  std::vector<Mat34> core_placements(std::span<const Mat34> skinning) const;
};

std::vector<Mat34> ElasticReference::State::core_placements(std::span<const Mat34> skinning) const {
  std::vector<Mat34> out(skinning.begin(), skinning.end());
  for (const Joint& j : rig.joints) {
    const Mat34& p = skinning[j.parent_bone];
    const Mat34& c = skinning[j.child_bone];
    const Quat qp(Eigen::Matrix3d(p.leftCols<3>())), qc(Eigen::Matrix3d(c.leftCols<3>()));
    const Eigen::Matrix3d half = qp.slerp(0.5, qc).toRotationMatrix();
    const Vec3 centre = 0.5 * (p * j.centre.homogeneous() + c * j.centre.homogeneous());
    Mat34 m;
    m.leftCols<3>() = half;
    m.col(3) = centre - half * j.centre;
    out.push_back(m);
  }
  return out;
}

std::vector<Plane> ElasticReference::State::planes(std::span<const Mat34> skinning) const {
  std::vector<Plane> out(contacts.size());
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    const ContactJoint& c = contacts[j];
    const Vec3 dp = (skinning[c.parent_bone].leftCols<3>() * c.axis).normalized();
    const Vec3 dc = (skinning[c.child_bone].leftCols<3>() * c.axis).normalized();
    const Vec3 sum = dp + dc;
    // Bent by less than a degree (a twist, or straight): no crease to protect. Folded back
    // onto itself: the bisector is undefined.
    if (dp.dot(dc) > std::cos(M_PI / 180.0) || sum.norm() < 1e-6) continue;
    out[j].normal = sum.normalized();
    out[j].point = 0.5 * (skinning[c.parent_bone] * c.centre.homogeneous() +
                          skinning[c.child_bone] * c.centre.homogeneous());
    out[j].active = true;
  }
  return out;
}

ElasticReference::ElasticReference(const Rig& rig, ElasticOptions options)
    : state_(std::make_unique<State>(rig, options)) {
  State& s = *state_;
  const Mesh& bind = rig.bind_mesh;
  validate_mesh(bind, rig.name);
  if (rig.weights.vertex_count() != bind.vertex_count())
    throw InputError(fmt::format("{}: {} weight rows for {} vertices", rig.name,
                                 rig.weights.vertex_count(), bind.vertex_count()));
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
  s.tets = detail::tetrahedralise(closed, options.cell_size * s.scale,
                                  options.facet_distance * s.scale, rig.name);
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
    Eigen::AlignedBox3d box;
    for (const std::uint32_t v : q) box.extend(X[v]);
    largest_extent = std::max(largest_extent, box.sizes().maxCoeff());
  }

  // Embed each surface vertex in the tet where its smallest barycentric coordinate is
  // largest: the containing tet, or the nearest one for a vertex just outside the volume.
  Eigen::AlignedBox3d bounds;
  for (const Vec3& p : X) bounds.extend(p);
  for (const Vec3& p : bind.positions) bounds.extend(p);
  {
    BoxGrid grid(bounds, largest_extent);
    for (std::size_t t = 0; t < nt; ++t) {
      Eigen::AlignedBox3d box;
      for (const std::uint32_t v : s.tets.tets[t]) box.extend(X[v]);
      grid.insert(box, static_cast<std::uint32_t>(t));
    }
    s.embedding_tet.resize(bind.vertex_count());
    s.embedding.resize(bind.vertex_count());
    for (std::size_t v = 0; v < bind.vertex_count(); ++v) {
      double best = -std::numeric_limits<double>::infinity();
      for (int ring = 1;
           ring <= grid.max_ring() && best == -std::numeric_limits<double>::infinity(); ring *= 2)
        grid.visit(bind.positions[v], ring, [&](std::uint32_t t) {
          const Tet& q = s.tets.tets[t];
          const Eigen::Vector4d b =
              barycentric({X[q[0]], X[q[1]], X[q[2]], X[q[3]]}, bind.positions[v]);
          if (b.minCoeff() > best) {
            best = b.minCoeff();
            s.embedding_tet[v] = q;
            s.embedding[v] = b;
          }
        });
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

  // Cores.
  s.core_bone.assign(nv, kFree);
  for (std::size_t i = 0; i < nv; ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < nb; ++b) {
      const Vec3 segment = tail[b] - head[b];
      const double length = segment.norm();
      const double t = length > 0.0
                           ? std::clamp((X[i] - head[b]).dot(segment) / (length * length), 0.0, 1.0)
                           : 0.0;
      const double axis_distance = (X[i] - (head[b] + t * segment)).norm();
      if (!(axis_distance < options.core_fraction * (axis_distance + depth[i]))) continue;
      // Distance along the bone beyond the joint's own core, and one tet further: a tet
      // whose corners are all rigid in two different cores would be sheared by force.
      double from_joint = std::numeric_limits<double>::infinity();
      const double clearance = std::max(options.cell_size, options.core_clearance) * s.scale;
      for (const Joint& j : rig.joints) {
        if (j.child_bone == static_cast<int>(b) || j.parent_bone == static_cast<int>(b))
          from_joint =
              std::min(from_joint, std::abs((X[i] - j.centre).dot(segment) / length) -
                                       options.joint_core_fraction * j.bind_radius - clearance);
      }
      if (!(axis_distance <= options.core_taper * from_joint)) continue;
      if (axis_distance < best) {
        best = axis_distance;
        s.core_bone[i] = static_cast<std::uint32_t>(b);
      }
    }
  }
  // Joint cores: the tet vertices within `joint_core_fraction` of the joint's bind radius
  // of its centre turn rigidly half way between the two bones (the joint's own rigid piece,
  // as the ends of real bones): the joint stays a hinge about its centre and the outer side
  // of a bend cannot thin into it. Half way, it sits symmetric about the bisector plane, so
  // it never crosses the contact planes of its own joint.
  for (std::size_t j = 0; j < rig.joints.size(); ++j) {
    const double radius = options.joint_core_fraction * rig.joints[j].bind_radius;
    for (std::size_t i = 0; i < nv; ++i)
      if ((X[i] - rig.joints[j].centre).norm() < radius)
        s.core_bone[i] = static_cast<std::uint32_t>(nb + j);
  }
  s.free_index.assign(nv, kFree);
  std::vector<std::uint32_t> core_index(nv, kFree);
  for (std::uint32_t i = 0; i < nv; ++i) {
    if (s.core_bone[i] == kFree) {
      s.free_index[i] = static_cast<std::uint32_t>(s.free_vertices.size());
      s.free_vertices.push_back(i);
    } else {
      core_index[i] = static_cast<std::uint32_t>(s.core_vertices.size());
      s.core_vertices.push_back(i);
    }
  }
  if (s.core_vertices.empty())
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
    for (const std::uint32_t v : s.core_vertices) anchored[find(v)] = true;
    for (std::uint32_t v = 0; v < nv; ++v)
      if (!anchored[find(v)])
        throw ReferenceError(fmt::format(
            "{}: elastic reference: a part of the volume holds no bone (nothing places it)",
            rig.name));
  }

  // The global step's matrix: sum_t w_t G_t^T G_t (a scalar Laplacian, shared by x, y, z).
  s.tet_weight.resize(nt);
  std::vector<Eigen::Triplet<double>> g;
  g.reserve(nt * 12);
  for (std::size_t t = 0; t < nt; ++t) {
    s.tet_weight[t] = s.rest_volume[t] * (1.0 + options.volume_weight);
    const Eigen::Matrix3d& B = s.rest_inverse[t];
    // F = sum_k (x_k - x_0) B.row(k - 1): F^T row r = sum_j h_j[r] x_j^T.
    const Vec3 h0 = -(B.row(0) + B.row(1) + B.row(2)).transpose();
    const std::array<Vec3, 4> h{h0, B.row(0).transpose(), B.row(1).transpose(),
                                B.row(2).transpose()};
    for (int j = 0; j < 4; ++j)
      for (int r = 0; r < 3; ++r)
        g.emplace_back(static_cast<int>(3 * t + r), static_cast<int>(s.tets.tets[t][j]), h[j][r]);
  }
  s.gradient.resize(static_cast<int>(3 * nt), static_cast<int>(nv));
  s.gradient.setFromTriplets(g.begin(), g.end());
  Eigen::VectorXd w(3 * nt);
  for (std::size_t t = 0; t < nt; ++t) w.segment<3>(3 * t).setConstant(s.tet_weight[t]);
  const SparseMatrix gtw = SparseMatrix(s.gradient.transpose()) * w.asDiagonal();
  const SparseMatrix a = gtw * s.gradient;
  // Split into free and core blocks.
  std::vector<Eigen::Triplet<double>> ff, fc;
  for (int col = 0; col < a.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
      const std::uint32_t r = s.free_index[it.row()];
      if (r == kFree) continue;
      if (s.free_index[it.col()] != kFree)
        ff.emplace_back(static_cast<int>(r), static_cast<int>(s.free_index[it.col()]), it.value());
      else
        fc.emplace_back(static_cast<int>(r), static_cast<int>(core_index[it.col()]), it.value());
    }
  const int nf = static_cast<int>(s.free_vertices.size());
  SparseMatrix aff(nf, nf);
  aff.setFromTriplets(ff.begin(), ff.end());
  s.coupling.resize(nf, static_cast<int>(s.core_vertices.size()));
  s.coupling.setFromTriplets(fc.begin(), fc.end());
  {
    std::vector<Eigen::Triplet<double>> rows;
    const SparseMatrix gtw_rows = gtw;  // column-major: iterate columns (tet rows)
    for (int col = 0; col < gtw_rows.outerSize(); ++col)
      for (SparseMatrix::InnerIterator it(gtw_rows, col); it; ++it)
        if (s.free_index[it.row()] != kFree)
          rows.emplace_back(static_cast<int>(s.free_index[it.row()]), col, it.value());
    s.gradient_t_free.resize(nf, static_cast<int>(3 * nt));
    s.gradient_t_free.setFromTriplets(rows.begin(), rows.end());
  }

  // Contact sets: per joint, free tet vertices and surface vertices near it, by bind side.
  for (const Joint& j : rig.joints) {
    ContactJoint c;
    c.parent_bone = j.parent_bone;
    c.child_bone = j.child_bone;
    c.centre = j.centre;
    c.axis = j.limb_axis.normalized();
    const double reach = options.contact_reach * (j.bind_radius + j.region_half_width);
    const double on_plane = 1e-9 * s.scale;
    for (const std::uint32_t v : s.free_vertices) {
      const Vec3 d = X[v] - j.centre;
      const double side = d.dot(c.axis);
      if (d.norm() > reach || std::abs(side) < on_plane) continue;
      c.tet_vertices.push_back(v);
      c.tet_side.push_back(side > 0.0 ? 1.0 : -1.0);
    }
    for (std::uint32_t v = 0; v < bind.vertex_count(); ++v) {
      const Vec3 d = bind.positions[v] - j.centre;
      const double side = d.dot(c.axis);
      if (d.norm() > reach || std::abs(side) < on_plane) continue;
      c.surface_vertices.push_back(v);
      c.surface_side.push_back(side > 0.0 ? 1.0 : -1.0);
    }
    s.contacts.push_back(std::move(c));
  }

  // Contact as a projective-dynamics constraint: each constrained free vertex is pulled
  // towards its projection onto the feasible side of every plane, with a weight of
  // `contact_weight` times its own diagonal. The constraint set is fixed (a feasible vertex's
  // target is where it is, which costs nothing at a fixed point), so the matrix stays
  // constant; the vertices next to the wall then balance against where the wall holds it,
  // not against where the unconstrained solve would have put it.
  s.contact_weight = Eigen::VectorXd::Zero(nf);
  if (options.contact_weight > 0.0) {
    for (const ContactJoint& c : s.contacts)
      for (const std::uint32_t v : c.tet_vertices) {
        const auto r = static_cast<Eigen::Index>(s.free_index[v]);
        s.contact_weight[r] = options.contact_weight * aff.coeff(r, r);
      }
    for (Eigen::Index r = 0; r < nf; ++r)
      if (s.contact_weight[r] > 0.0) aff.coeffRef(r, r) += s.contact_weight[r];
  }
  if (nf > 0) {
    s.solver.compute(aff);
    if (s.solver.info() != Eigen::Success)
      throw ReferenceError(
          fmt::format("{}: elastic reference: the system cannot be factored", rig.name));
  }
}

ElasticReference::~ElasticReference() = default;

std::size_t ElasticReference::tet_count() const {
  return state_->tets.tets.size();
}
std::size_t ElasticReference::tet_vertex_count() const {
  return state_->tets.vertices.size();
}
std::size_t ElasticReference::core_vertex_count() const {
  return state_->core_vertices.size();
}
std::vector<std::size_t> ElasticReference::core_sizes() const {
  std::vector<std::size_t> sizes(state_->rig.skeleton.bone_count() + state_->rig.joints.size(), 0);
  for (const std::uint32_t core : state_->core_bone)
    if (core != kFree) ++sizes[core];
  return sizes;
}
const WarningLog& ElasticReference::warnings() const {
  return state_->warnings;
}

std::vector<ElasticFrame> ElasticReference::solve(std::span<const Pose> poses,
                                                  const std::function<void()>& check_stop) const {
  const State& s = *state_;
  const Rig& rig = s.rig;
  const std::size_t nv = s.tets.vertices.size(), nt = s.tets.tets.size();
  const std::size_t nf = s.free_vertices.size(), nc = s.core_vertices.size();
  const std::vector<Vec3>& rest = s.tets.vertices;
  const double gap = s.options.contact_gap * s.scale;

  std::vector<Vec3> x = rest;  // current tet-vertex positions
  Pose previous = Pose::identity(rig.skeleton.bone_count());
  std::vector<Mat34> previous_skinning = rig.skeleton.skinning_matrices(previous);
  Eigen::MatrixXd targets(3 * nt, 3);
  Eigen::MatrixXd core_positions(nc, 3), free_positions(nf, 3);
  Eigen::MatrixXd u(nf, 3), g(nf, 3), f_previous(nf, 3), g_previous(nf, 3);
  Eigen::MatrixXd delta_f(3 * nf, kHistory), delta_g(3 * nf, kHistory);
  std::vector<ElasticFrame> frames;
  frames.reserve(poses.size());

  auto blended = [&](std::span<const Mat34> skinning, std::uint32_t v) {
    return LinearBlendSkinning::blended_matrix(rig.weights.of(s.nearest_surface[v]), skinning);
  };
  auto project_contacts = [&](const std::vector<Plane>& planes) {
    for (std::size_t j = 0; j < s.contacts.size(); ++j) {
      if (!planes[j].active) continue;
      const ContactJoint& c = s.contacts[j];
      for (std::size_t k = 0; k < c.tet_vertices.size(); ++k) {
        Vec3& p = x[c.tet_vertices[k]];
        const double d = c.tet_side[k] * (p - planes[j].point).dot(planes[j].normal);
        if (d < gap) p += (gap - d) * c.tet_side[k] * planes[j].normal;
      }
    }
  };

  for (const Pose& pose : poses) {
    ElasticFrame frame;
    double largest = 0.0;
    for (std::size_t b = 0; b < pose.local.size(); ++b)
      largest = std::max(largest, rotation_angle_deg(previous.local[b], pose.local[b]));
    const unsigned steps =
        s.options.max_step_deg > 0.0
            ? std::max(1u,
                       static_cast<unsigned>(std::ceil(largest / s.options.max_step_deg - 1e-9)))
            : 1u;
    for (unsigned step = 1; step <= steps; ++step) {
      if (check_stop) check_stop();
      const bool last = step == steps;
      const std::vector<Mat34> skinning =
          last ? rig.skeleton.skinning_matrices(pose)
               : rig.skeleton.skinning_matrices(
                     interpolate(previous, pose, static_cast<double>(step) / steps));
      // Warm start: the previous solution moved by the change of each vertex's LBS placement
      // (exact for a rigid motion); cores go where their bone puts them.
      const std::vector<Mat34> placements = s.core_placements(skinning);
      for (std::size_t i = 0; i < nv; ++i) {
        if (s.core_bone[i] != kFree) {
          x[i] = placements[s.core_bone[i]] * rest[i].homogeneous();
        } else {
          x[i] += (blended(skinning, static_cast<std::uint32_t>(i)) -
                   blended(previous_skinning, static_cast<std::uint32_t>(i))) *
                  rest[i].homogeneous();
        }
      }
      for (std::size_t k = 0; k < nc; ++k)
        core_positions.row(k) = x[s.core_vertices[k]].transpose();
      const Eigen::MatrixXd core_rhs = s.coupling * core_positions;
      const std::vector<Plane> planes = s.planes(skinning);
      project_contacts(planes);
      const double tolerance = (last ? s.options.tolerance : s.options.step_tolerance) * s.scale;
      bool converged = nf == 0;
      frame.residual = 0.0;
      std::size_t history = 0, next_column = 0;
      bool have_previous = false;
      double previous_norm = 0.0;
      for (unsigned it = 0; it < s.options.max_iterations && !converged; ++it) {
        // A load step can take hundreds of iterations (seconds under the sanitizers).
        if (check_stop && it > 0 && it % 16 == 0) check_stop();
        // Local step: per tet, the rotation and the volume-preserving projection of F.
        tbb::parallel_for(std::size_t{0}, nt, [&](std::size_t t) {
          const Tet& q = s.tets.tets[t];
          Eigen::Matrix3d ds;
          ds << x[q[1]] - x[q[0]], x[q[2]] - x[q[0]], x[q[3]] - x[q[0]];
          const Eigen::Matrix3d f = ds * s.rest_inverse[t];
          const Eigen::JacobiSVD<Eigen::Matrix3d> svd(f, Eigen::ComputeFullU | Eigen::ComputeFullV);
          Eigen::Matrix3d u = svd.matrixU();
          Vec3 sigma = svd.singularValues();
          // Keep U V^T a rotation: an inverted tet's smallest singular value turns negative.
          if ((u * svd.matrixV().transpose()).determinant() < 0.0) {
            u.col(2) = -u.col(2);
            sigma[2] = -sigma[2];
          }
          const Eigen::Matrix3d rotation = u * svd.matrixV().transpose();
          const Eigen::Matrix3d volume =
              u * project_volume(sigma).asDiagonal() * svd.matrixV().transpose();
          const Eigen::Matrix3d target =
              (rotation + s.options.volume_weight * volume) / (1.0 + s.options.volume_weight);
          targets.block<3, 3>(static_cast<Eigen::Index>(3 * t), 0) = target.transpose();
        });
        // Global step.
        Eigen::MatrixXd rhs = s.gradient_t_free * targets - core_rhs;
        if (s.options.contact_weight > 0.0) {
          const std::vector<Vec3> now = x;
          project_contacts(planes);  // x: the contact-feasible targets
          for (std::size_t k = 0; k < nf; ++k) {
            const auto r = static_cast<Eigen::Index>(k);
            if (s.contact_weight[r] > 0.0)
              rhs.row(r) += s.contact_weight[r] * x[s.free_vertices[k]].transpose();
          }
          x = now;
        }
        free_positions = s.solver.solve(rhs);
        for (std::size_t k = 0; k < nf; ++k) {
          u.row(static_cast<Eigen::Index>(k)) = x[s.free_vertices[k]].transpose();
          x[s.free_vertices[k]] = free_positions.row(static_cast<Eigen::Index>(k)).transpose();
        }
        // Contact: a vertex the solve pushed across a bisector goes back to the plane (+gap).
        project_contacts(planes);
        for (std::size_t k = 0; k < nf; ++k)
          g.row(static_cast<Eigen::Index>(k)) = x[s.free_vertices[k]].transpose();
        // The residual is the move of a whole plain iteration (solve and projection): at a
        // fixed point the solve may keep pushing a contact vertex that the projection puts
        // back, which is no move.
        const Eigen::MatrixXd f = g - u;
        const double moved = std::sqrt(f.squaredNorm() / static_cast<double>(nf));
        ++frame.iterations;
        frame.residual = moved / s.scale;
        converged = moved < tolerance;
        if (!std::isfinite(moved) || converged) break;  // x holds g: feasible
        // Anderson acceleration (Walker and Ni 2011; for projective dynamics, Peng et al.
        // 2018) of the fixed-point map u -> g(u), restarted when the residual grows.
        const double norm = f.norm();
        const bool restart = have_previous && norm > previous_norm;
        if (restart) {
          // The extrapolation made things worse: forget the history, take the plain step.
          history = next_column = 0;
          have_previous = false;
        }
        if (have_previous) {
          const int column = static_cast<int>(next_column);
          const Eigen::Map<const Eigen::VectorXd> fv(f.data(), f.size()), gv(g.data(), g.size());
          const Eigen::Map<const Eigen::VectorXd> fp(f_previous.data(), f.size()),
              gp(g_previous.data(), g.size());
          delta_f.col(column) = fv - fp;
          delta_g.col(column) = gv - gp;
          next_column = (next_column + 1) % kHistory;
          history = std::min(history + 1, kHistory);
        }
        f_previous = f;
        g_previous = g;
        have_previous = true;
        previous_norm = norm;
        if (history > 0 && !restart) {
          // Columns in storage order (deterministic), the oldest possibly overwritten.
          const Eigen::MatrixXd df = delta_f.leftCols(static_cast<Eigen::Index>(history));
          const Eigen::MatrixXd dg = delta_g.leftCols(static_cast<Eigen::Index>(history));
          Eigen::MatrixXd normal = df.transpose() * df;
          normal.diagonal().array() += 1e-8 * normal.diagonal().maxCoeff() + 1e-300;
          const Eigen::Map<const Eigen::VectorXd> fv(f.data(), f.size());
          const Eigen::VectorXd gamma = normal.ldlt().solve(df.transpose() * fv);
          Eigen::MatrixXd accelerated = g;
          Eigen::Map<Eigen::VectorXd>(accelerated.data(), accelerated.size()) -= dg * gamma;
          for (std::size_t k = 0; k < nf; ++k)
            x[s.free_vertices[k]] = accelerated.row(static_cast<Eigen::Index>(k)).transpose();
        }
      }
      // End on the plain iterate (contact-feasible), not on an extrapolated one.
      if (have_previous)
        for (std::size_t k = 0; k < nf; ++k)
          x[s.free_vertices[k]] = g.row(static_cast<Eigen::Index>(k)).transpose();
      if (last) frame.converged = converged;
      previous_skinning = skinning;
    }
    previous = pose;

    // Embedded surface, then the same half-spaces for the surface vertices.
    frame.positions.resize(rig.bind_mesh.vertex_count());
    for (std::size_t v = 0; v < frame.positions.size(); ++v) {
      const Tet& q = s.embedding_tet[v];
      const Eigen::Vector4d& b = s.embedding[v];
      frame.positions[v] = b[0] * x[q[0]] + b[1] * x[q[1]] + b[2] * x[q[2]] + b[3] * x[q[3]];
    }
    const std::vector<Plane> planes = s.planes(previous_skinning);
    for (std::size_t j = 0; j < s.contacts.size(); ++j) {
      if (!planes[j].active) continue;
      const ContactJoint& c = s.contacts[j];
      for (std::size_t k = 0; k < c.surface_vertices.size(); ++k) {
        Vec3& p = frame.positions[c.surface_vertices[k]];
        const double d = c.surface_side[k] * (p - planes[j].point).dot(planes[j].normal);
        if (d < gap) p += (gap - d) * c.surface_side[k] * planes[j].normal;
      }
    }
    for (std::size_t t = 0; t < nt; ++t) {
      const Tet& q = s.tets.tets[t];
      const double volume = (x[q[1]] - x[q[0]]).cross(x[q[2]] - x[q[0]]).dot(x[q[3]] - x[q[0]]);
      if (!(volume > 0.0)) ++frame.inverted_tets;
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace ccm::validators
