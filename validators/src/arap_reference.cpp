// ArapReference: the one translation unit that compiles CGAL's Surface_mesh_deformation.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/validators/arap_reference.hpp>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <utility>

#include "arap_energy.hpp"

namespace ccm::validators {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;
// Smooth-rotation-enhanced ARAP (Levi and Gotsman 2014): the original ARAP energy (Sorkine
// and Alexa 2007, cotangent weights) plus a term pulling neighbouring rotations together,
// weighted by alpha. alpha = 0 is the original ARAP exactly. One instantiation serves both.
using Deformation =
    CGAL::Surface_mesh_deformation<SurfaceMesh, CGAL::Default, CGAL::Default, CGAL::SRE_ARAP>;

constexpr std::uint32_t kLbsPlacement = ArapReference::kLbsPlacement;

// The pose as a flat key: every local transform's matrix entries, exactly.
std::vector<double> pose_key(const Pose& pose) {
  std::vector<double> key;
  key.reserve(pose.local.size() * 16);
  for (const Affine& a : pose.local)
    for (int i = 0; i < 16; ++i) key.push_back(a.matrix().data()[i]);
  return key;
}

// Steps needed so that no bone's local rotation grows by more than `max_step_deg` per step.
unsigned load_steps(const Pose& pose, double max_step_deg) {
  double largest = 0.0;
  for (const Affine& a : pose.local)
    largest = std::max(largest, Eigen::AngleAxisd(a.rotation()).angle() * 180.0 / M_PI);
  if (!(max_step_deg > 0.0)) return 1;
  return std::max(1u, static_cast<unsigned>(std::ceil(largest / max_step_deg - 1e-9)));
}

// The pose a fraction t of the way from the rest pose: each local transform's rotation
// slerped from identity, its translation and scale/shear interpolated linearly.
Pose interpolate(const Pose& pose, double t) {
  Pose partial = pose;
  for (Affine& a : partial.local) {
    Eigen::Matrix3d rotation, scaling;
    a.computeRotationScaling(&rotation, &scaling);
    const Quat q = Quat::Identity().slerp(t, Quat(rotation));
    const Eigen::Matrix3d s =
        Eigen::Matrix3d::Identity() + t * (scaling - Eigen::Matrix3d::Identity());
    const Vec3 translation = t * a.translation();
    a = Affine::Identity();
    a.linear() = q.toRotationMatrix() * s;
    a.translation() = translation;
  }
  return partial;
}

}  // namespace

struct ArapReference::State {
  State(const Rig& r, ArapOptions o) : rig(r), options(o), energy(r.bind_mesh) {}

  const Rig& rig;
  ArapOptions options;
  detail::ArapEnergy energy;
  SurfaceMesh mesh;  // the deformation writes its solution here; guarded by `mutex`
  std::unique_ptr<Deformation> deformation;
  std::vector<std::uint32_t> controls;
  std::vector<std::uint32_t> control_bones;  // kLbsPlacement: placed by LBS, not one bone
  WarningLog warnings;
  // The region CGAL solves: free vertices and the controls within two edges of one. Farther
  // controls only move rigidly and are placed directly (see the constructor).
  std::vector<std::uint32_t> roi;
  std::vector<std::size_t> roi_controls;  // indices into `controls` of the controls in `roi`
  // Vertices whose energy term depends on a free position: free vertices and controls next
  // to one. The convergence test sums only these (the rest is constant for the pose).
  std::vector<std::uint32_t> energy_vertices;
  mutable std::mutex mutex;
  std::map<std::vector<double>, ReferenceShape> cache;

  // Where control k goes under the skinning matrices: rigidly with its bone, or by LBS.
  Vec3 place(std::size_t k, std::span<const Mat34> skinning) const {
    const Vec3& v0 = rig.bind_mesh.positions[controls[k]];
    if (control_bones[k] == kLbsPlacement)
      return LinearBlendSkinning::blended_matrix(rig.weights.of(controls[k]), skinning) *
             v0.homogeneous();
    return skinning[control_bones[k]] * v0.homogeneous();
  }
};

ArapReference::ArapReference(const Rig& rig, ArapOptions options)
    : state_(std::make_unique<State>(rig, options)) {
  State& s = *state_;
  const Mesh& bind = rig.bind_mesh;
  validate_mesh(bind, rig.name);
  if (rig.weights.vertex_count() != bind.vertex_count())
    throw InputError(fmt::format("{}: {} weight rows for {} vertices", rig.name,
                                 rig.weights.vertex_count(), bind.vertex_count()));
  for (const Vec3& p : bind.positions) s.mesh.add_vertex(Point(p.x(), p.y(), p.z()));
  for (std::size_t t = 0; t < bind.triangles.size(); ++t) {
    const Triangle& tri = bind.triangles[t];
    if (s.mesh.add_face(VertexIndex(tri[0]), VertexIndex(tri[1]), VertexIndex(tri[2])) ==
        SurfaceMesh::null_face())
      throw InputError(fmt::format(
          "{}: ARAP reference: triangle {} makes the mesh non-manifold; CGAL cannot deform it",
          rig.name, t));
  }
  for (std::uint32_t v = 0; v < bind.vertex_count(); ++v) {
    const Influence d = rig.weights.dominant(v);
    if (d.weight >= options.dominance_threshold) {
      s.controls.push_back(v);
      s.control_bones.push_back(d.bone);
    }
  }
  if (s.controls.empty())
    throw InputError(fmt::format(
        "{}: ARAP reference: no vertex has a bone weight >= {} (nothing to anchor the solve)",
        rig.name, options.dominance_threshold));

  // A connected component with no control vertex would leave ARAP free to move it anywhere
  // (the factorisation need not notice the singularity: the result would be silently
  // arbitrary). Its vertices, and vertices on no face, are pinned to their LBS placement.
  {
    std::vector<std::uint32_t> parent(bind.vertex_count());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (const Triangle& t : bind.triangles) {
      parent[find(t[1])] = find(t[0]);
      parent[find(t[2])] = find(t[0]);
    }
    std::vector<bool> anchored(bind.vertex_count(), false);
    for (const std::uint32_t v : s.controls) anchored[find(v)] = true;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> all;
    for (std::size_t k = 0; k < s.controls.size(); ++k)
      all.emplace_back(s.controls[k], s.control_bones[k]);
    std::size_t pinned = 0;
    for (std::uint32_t v = 0; v < bind.vertex_count(); ++v)
      if (!anchored[find(v)]) {
        all.emplace_back(v, kLbsPlacement);
        ++pinned;
      }
    if (pinned > 0) {
      std::sort(all.begin(), all.end());
      s.controls.clear();
      s.control_bones.clear();
      for (const auto& [v, bone] : all) {
        s.controls.push_back(v);
        s.control_bones.push_back(bone);
      }
      s.warnings.add("arap_unanchored_component",
                     fmt::format("{}: {} vertices lie in connected components with no vertex "
                                 "dominated by one bone; the ARAP reference places them by LBS",
                                 rig.name, pinned));
    }
  }

  // Graph distance (in edges, capped at 3) from the nearest free vertex.
  std::vector<std::vector<std::uint32_t>> neighbours(bind.vertex_count());
  for (const Triangle& t : bind.triangles)
    for (int k = 0; k < 3; ++k) {
      neighbours[t[k]].push_back(t[(k + 1) % 3]);
      neighbours[t[(k + 1) % 3]].push_back(t[k]);
    }
  std::vector<bool> is_control(bind.vertex_count(), false);
  for (const std::uint32_t v : s.controls) is_control[v] = true;
  std::vector<int> distance(bind.vertex_count(), 3);
  std::vector<std::uint32_t> frontier;
  for (std::uint32_t v = 0; v < bind.vertex_count(); ++v)
    if (!is_control[v]) {
      distance[v] = 0;
      frontier.push_back(v);
    }
  for (int d = 1; d <= 2; ++d) {
    std::vector<std::uint32_t> next;
    for (const std::uint32_t v : frontier)
      for (const std::uint32_t w : neighbours[v])
        if (distance[w] > d) {
          distance[w] = d;
          next.push_back(w);
        }
    frontier = std::move(next);
  }
  // A free vertex's right-hand side uses its neighbours' rotations, and a neighbour's
  // rotation uses that neighbour's own neighbours: so controls up to two edges away must
  // sit at their targets inside the region. Controls beyond are rigid copies of their bone.
  const int roi_reach = options.solve_near_free_vertices_only ? 2 : 3;
  const int energy_reach = options.solve_near_free_vertices_only ? 1 : 3;
  const bool any_free = s.controls.size() < bind.vertex_count();
  for (std::uint32_t v = 0; v < bind.vertex_count(); ++v) {
    if (any_free && distance[v] <= roi_reach) s.roi.push_back(v);
    if (distance[v] <= energy_reach) s.energy_vertices.push_back(v);
  }
  for (std::size_t k = 0; k < s.controls.size(); ++k)
    if (any_free && distance[s.controls[k]] <= roi_reach) s.roi_controls.push_back(k);
  if (s.roi.empty()) return;  // every vertex is a control: each pose is a rigid placement

  s.deformation = std::make_unique<Deformation>(s.mesh);
  s.deformation->set_sre_arap_alpha(options.bending_alpha);
  std::vector<VertexIndex> roi;
  for (const std::uint32_t v : s.roi) roi.push_back(VertexIndex(v));
  s.deformation->insert_roi_vertices(roi.begin(), roi.end());
  for (const std::size_t k : s.roi_controls)
    s.deformation->insert_control_vertex(VertexIndex(s.controls[k]));
  // Factor once: the system depends only on the bind shape and the control set.
  if (!s.deformation->preprocess())
    throw InputError(fmt::format(
        "{}: ARAP reference: the system is singular (a connected component without a control "
        "vertex, or degenerate faces)",
        rig.name));
}

ArapReference::~ArapReference() = default;

const std::vector<std::uint32_t>& ArapReference::control_vertices() const {
  return state_->controls;
}
const WarningLog& ArapReference::warnings() const {
  return state_->warnings;
}

const std::vector<std::uint32_t>& ArapReference::control_bones() const {
  return state_->control_bones;
}
double ArapReference::energy(std::span<const Vec3> positions) const {
  if (positions.size() != state_->rig.bind_mesh.vertex_count())
    throw LogicError(fmt::format("{}: ARAP energy of {} positions, the bind mesh has {}",
                                 state_->rig.name, positions.size(),
                                 state_->rig.bind_mesh.vertex_count()));
  return state_->energy(positions);
}

std::size_t ArapReference::cached_poses() const {
  std::lock_guard lock(state_->mutex);
  return state_->cache.size();
}

ReferenceShape ArapReference::solve(const Pose& pose) const {
  State& s = *state_;
  const std::vector<Mat34> skinning = s.rig.skeleton.skinning_matrices(pose);
  const std::vector<double> key = pose_key(pose);
  std::lock_guard lock(s.mutex);
  if (const auto hit = s.cache.find(key); hit != s.cache.end()) return hit->second;

  const Mesh& bind = s.rig.bind_mesh;
  ReferenceShape shape;
  shape.positions.resize(bind.vertex_count());
  // Every control sits at its bone's rigid placement; CGAL solves (and rewrites) the region.
  shape.positions = bind.positions;
  for (std::size_t k = 0; k < s.controls.size(); ++k)
    shape.positions[s.controls[k]] = s.place(k, skinning);
  auto read_back = [&] {
    for (const std::uint32_t v : s.roi) {
      const Point& p = s.mesh.point(VertexIndex(v));
      shape.positions[v] = Vec3(p.x(), p.y(), p.z());
    }
  };
  // Runs local/global steps until the relative energy change drops below `tolerance`.
  // One step per call (CGAL's own energy test off), so the iterations are counted and the
  // energy recomputed here. Returns true when converged.
  const double rigid_floor = 1e-14 * s.energy.scale();
  auto iterate = [&](unsigned budget, double tolerance) {
    double previous = 0.0;
    for (unsigned it = 1; it <= budget; ++it) {
      s.deformation->deform(1, 0.0);
      read_back();
      const double energy = s.energy.partial(s.energy_vertices, shape.positions);
      ++shape.iterations;
      shape.final_energy = energy;
      if (energy <= rigid_floor) {  // a rigid motion: nothing left to minimise
        shape.final_energy_change = 0.0;
        return true;
      }
      if (it > 1) {
        shape.final_energy_change = std::abs(previous - energy) / energy;
        if (shape.final_energy_change < tolerance) return true;
      }
      previous = energy;
    }
    return false;
  };

  // Start from the bind shape every time (the result depends on the pose only) and load the
  // pose in steps of at most max_step_deg: one big step lets the first Laplacian solve
  // collapse the joint, and ARAP then settles in a folded local minimum.
  if (!s.deformation) {  // no free vertex: the rigid placement is the solution
    shape.converged = true;
    shape.final_energy = s.energy(shape.positions);
    s.cache.emplace(key, shape);
    return shape;
  }
  s.deformation->reset();
  const unsigned steps = load_steps(pose, s.options.max_step_deg);
  for (unsigned step = 1; step <= steps; ++step) {
    const double t = static_cast<double>(step) / steps;
    const std::vector<Mat34> partial =
        step == steps ? skinning : s.rig.skeleton.skinning_matrices(interpolate(pose, t));
    for (const std::size_t k : s.roi_controls) {
      const std::uint32_t v = s.controls[k];
      const Vec3 target = s.place(k, partial);
      s.deformation->set_target_position(VertexIndex(v), Point(target.x(), target.y(), target.z()));
    }
    if (step < steps) {
      iterate(s.options.max_iterations, s.options.step_tolerance);
    } else {
      // Convergence is judged on the final pose alone.
      const unsigned before = shape.iterations;
      shape.converged = iterate(s.options.max_iterations, s.options.tolerance);
      shape.final_step_iterations = shape.iterations - before;
    }
  }
  shape.final_energy = s.energy(shape.positions);  // the whole mesh's, as energy() gives it
  for (const Vec3& p : shape.positions)
    if (!p.allFinite())
      throw InputError(
          fmt::format("{}: ARAP reference produced a non-finite position "
                      "(singular system for this pose)",
                      s.rig.name));
  s.cache.emplace(key, shape);
  return shape;
}

}  // namespace ccm::validators
