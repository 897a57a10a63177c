// ElasticReference's solve: load steps from the previous pose, each minimising the tissue's
// Neo-Hookean energy (plus the contact penalty) over the free tet vertices by Newton's
// method with a projected Hessian and a backtracking line search; a step that does not
// converge (or whose warm start would invert a tet) is halved. The set-up is in
// elastic_model.cpp, the contact penalty in elastic_contact.cpp.
#include <tbb/parallel_for.h>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <ccm/deform/lbs.hpp>
#include <cmath>
#include <numeric>

#include "elastic_state.hpp"

namespace ccm::validators {
namespace {

using elastic::kFree;
using elastic::Plane;
using elastic::Tet;
using SparseMatrix = Eigen::SparseMatrix<double>;
using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Vector12 = Eigen::Matrix<double, 12, 1>;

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

}  // namespace

ElasticReference::~ElasticReference() = default;

std::size_t ElasticReference::tet_count() const {
  return state_->tets.tets.size();
}
std::size_t ElasticReference::tet_vertex_count() const {
  return state_->tets.vertices.size();
}
std::vector<std::array<Vec3, 4>> ElasticReference::rest_tets() const {
  const detail::TetMesh& m = state_->tets;
  std::vector<std::array<Vec3, 4>> out;
  out.reserve(m.tets.size());
  for (const auto& t : m.tets)
    out.push_back({m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]], m.vertices[t[3]]});
  return out;
}
std::vector<Vec3> ElasticReference::tet_vertices() const {
  return state_->tets.vertices;
}
std::vector<ElasticReference::Embedding> ElasticReference::surface_embedding() const {
  const State& s = *state_;
  const std::vector<Vec3>& X = s.tets.vertices;
  std::vector<Embedding> out;
  if (s.surface_is_tet_boundary) {
    // The first tet (in the mesh's order) of which the vertex is a corner, coordinate 1 there.
    const std::size_t n = s.rig.bind_mesh.vertex_count();
    out.resize(n);
    std::vector<bool> found(n, false);
    for (const Tet& q : s.tets.tets)
      for (int k = 0; k < 4; ++k)
        if (q[k] < n && !found[q[k]]) {
          found[q[k]] = true;
          out[q[k]] = {{X[q[0]], X[q[1]], X[q[2]], X[q[3]]}, Eigen::Vector4d::Unit(k)};
        }
    return out;
  }
  out.reserve(s.embedding.size());
  for (std::size_t v = 0; v < s.embedding.size(); ++v) {
    const auto& t = s.embedding_tet[v];
    out.push_back({{X[t[0]], X[t[1]], X[t[2]], X[t[3]]}, s.embedding[v]});
  }
  return out;
}
bool ElasticReference::surface_is_tet_boundary() const {
  return state_->surface_is_tet_boundary;
}
std::size_t ElasticReference::core_vertex_count() const {
  return static_cast<std::size_t>(std::count_if(state_->core_bone.begin(), state_->core_bone.end(),
                                                [](std::uint32_t b) { return b != kFree; }));
}
std::vector<std::size_t> ElasticReference::core_sizes() const {
  std::vector<std::size_t> sizes(state_->rig.skeleton.bone_count(), 0);
  for (const std::uint32_t core : state_->core_bone)
    if (core != kFree) ++sizes[core];
  return sizes;
}
std::vector<int> ElasticReference::core_of_tet_vertices() const {
  std::vector<int> out;
  out.reserve(state_->core_bone.size());
  for (const std::uint32_t core : state_->core_bone)
    out.push_back(core == kFree ? -1 : static_cast<int>(core));
  return out;
}
const WarningLog& ElasticReference::warnings() const {
  return state_->warnings;
}

namespace {

// The unknowns of one solve and the fixed sparsity of their Hessian: the tissue tet
// vertices near the joints the clip moves, three coordinates each.
class NewtonSystem {
 public:
  NewtonSystem(const ElasticReference::State& s, std::vector<std::uint32_t> free_vertices)
      : s_(s), free_vertices_(std::move(free_vertices)) {
    const std::size_t nv = s.tets.vertices.size();
    free_index_.assign(nv, kFree);
    for (std::size_t k = 0; k < free_vertices_.size(); ++k)
      free_index_[free_vertices_[k]] = static_cast<std::uint32_t>(k);
    for (std::uint32_t t = 0; t < s.tets.tets.size(); ++t)
      for (const std::uint32_t v : s.tets.tets[t])
        if (free_index_[v] != kFree) {
          active_tets_.push_back(t);
          break;
        }
    // Lower triangle of the 3n x 3n Hessian: a 3x3 block per pair of free corners of a tet.
    const int n = static_cast<int>(3 * free_vertices_.size());
    std::vector<Eigen::Triplet<double>> entries;
    for (std::size_t k = 0; k < free_vertices_.size(); ++k)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j <= i; ++j)
          entries.emplace_back(static_cast<int>(3 * k) + i, static_cast<int>(3 * k) + j, 0.0);
    for (const std::uint32_t t : active_tets_)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const std::uint32_t fa = free_index_[s.tets.tets[t][a]],
                              fb = free_index_[s.tets.tets[t][b]];
          if (fa == kFree || fb == kFree || fa <= fb) continue;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              entries.emplace_back(static_cast<int>(3 * fa) + i, static_cast<int>(3 * fb) + j, 0.0);
        }
    hessian_.resize(n, n);
    hessian_.setFromTriplets(entries.begin(), entries.end());
    hessian_.makeCompressed();
    // Where each tet's 12 x 12 entries go (-1: a prescribed corner, or the upper triangle).
    const auto slot = [&](int row, int col) {
      const int* begin = hessian_.innerIndexPtr() + hessian_.outerIndexPtr()[col];
      const int* end = hessian_.innerIndexPtr() + hessian_.outerIndexPtr()[col + 1];
      return static_cast<int>(std::lower_bound(begin, end, row) - hessian_.innerIndexPtr());
    };
    scatter_.assign(active_tets_.size() * 144, -1);
    for (std::size_t e = 0; e < active_tets_.size(); ++e)
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const std::uint32_t fa = free_index_[s.tets.tets[active_tets_[e]][a]];
          const std::uint32_t fb = free_index_[s.tets.tets[active_tets_[e]][b]];
          if (fa == kFree || fb == kFree) continue;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
              const int row = static_cast<int>(3 * fa) + i, col = static_cast<int>(3 * fb) + j;
              if (row >= col) scatter_[e * 144 + (3 * a + i) * 12 + 3 * b + j] = slot(row, col);
            }
        }
    diagonal_.resize(free_vertices_.size());
    for (std::size_t k = 0; k < free_vertices_.size(); ++k)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          diagonal_[k][3 * i + j] =
              i >= j ? slot(static_cast<int>(3 * k) + i, static_cast<int>(3 * k) + j) : -1;
    solver_.cholmod().print = 0;  // a failed factorisation is an answer here, not a message
    if (n > 0) solver_.analyzePattern(hessian_);
    element_hessian_.resize(active_tets_.size());
    element_gradient_.resize(active_tets_.size());
    element_energy_.resize(active_tets_.size());
  }

  std::size_t unknowns() const { return free_vertices_.size(); }
  const std::vector<std::uint32_t>& free_vertices() const { return free_vertices_; }
  bool is_free(std::uint32_t v) const { return free_index_[v] != kFree; }

  // The tissue's energy at x (+infinity if a tet is inverted), plus the contact penalty.
  double energy(const std::vector<Vec3>& x, const std::vector<Plane>& planes) {
    tbb::parallel_for(std::size_t{0}, active_tets_.size(), [&](std::size_t e) {
      element_energy_[e] = s_.rest_volume[active_tets_[e]] * s_.material.energy(deformation(x, e));
    });
    return std::accumulate(element_energy_.begin(), element_energy_.end(), 0.0) +
           s_.contact_energy(planes, x);
  }

  bool feasible(const std::vector<Vec3>& x) const {
    for (std::size_t e = 0; e < active_tets_.size(); ++e)
      if (!(deformation(x, e).determinant() > 0.0)) return false;
    return true;
  }

  // One Newton direction at x: returns false if the Hessian cannot be factored. `step` gets
  // the move per free vertex, `decrement` = -g . step (the energy a full step of the local
  // quadratic model releases, doubled).
  //
  // Per-tet projection keeps every step a descent, but where the tissue buckles (the inner
  // elbow past 100 degrees) it changes tets the whole is stable without, and Newton slows to
  // a crawl. So near the solution (`exact_first`) the exact Hessian is tried first, and the
  // projected one only where the exact one is not positive definite.
  bool direction(const std::vector<Vec3>& x, const std::vector<Plane>& planes,
                 std::vector<Vec3>& step, double& decrement, bool exact_first) {
    if (exact_first && assemble_and_solve(x, planes, step, decrement, false)) return true;
    return assemble_and_solve(x, planes, step, decrement, true);
  }

 private:
  bool assemble_and_solve(const std::vector<Vec3>& x, const std::vector<Plane>& planes,
                          std::vector<Vec3>& step, double& decrement, bool project) {
    tbb::parallel_for(std::size_t{0}, active_tets_.size(), [&](std::size_t e) {
      const Eigen::Matrix3d F = deformation(x, e);
      const std::array<Vec3, 4> h = shape_gradients(e);
      const double volume = s_.rest_volume[active_tets_[e]];
      const Eigen::Matrix3d P = s_.material.stress(F);
      // vec(F) = B x_e with B(i + 3j, 3a + i) = h_a[j] (column-major vec, corners stacked).
      Eigen::Matrix<double, 9, 12> B = Eigen::Matrix<double, 9, 12>::Zero();
      for (int a = 0; a < 4; ++a) {
        element_gradient_[e].segment<3>(3 * a) = volume * P * h[a];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) B(i + 3 * j, 3 * a + i) = h[a][j];
      }
      element_hessian_[e] = volume * B.transpose() * s_.material.hessian(F, project) * B;
    });
    const std::size_t nv = x.size();
    std::vector<Vec3> gradient(nv, Vec3::Zero());
    std::vector<Eigen::Matrix3d> contact(nv, Eigen::Matrix3d::Zero());
    double* values = hessian_.valuePtr();
    std::fill(values, values + hessian_.nonZeros(), 0.0);
    for (std::size_t e = 0; e < active_tets_.size(); ++e) {
      const Tet& q = s_.tets.tets[active_tets_[e]];
      for (int a = 0; a < 4; ++a) gradient[q[a]] += element_gradient_[e].segment<3>(3 * a);
      const int* to = scatter_.data() + e * 144;
      const double* from = element_hessian_[e].data();  // symmetric: order does not matter
      for (int k = 0; k < 144; ++k)
        if (to[k] >= 0) values[to[k]] += from[k];
    }
    s_.add_contact_derivatives(planes, x, gradient, contact);
    Eigen::VectorXd g(3 * unknowns());
    for (std::size_t k = 0; k < unknowns(); ++k) {
      const std::uint32_t v = free_vertices_[k];
      g.segment<3>(static_cast<Eigen::Index>(3 * k)) = gradient[v];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j <= i; ++j) values[diagonal_[k][3 * i + j]] += contact[v](i, j);
    }
    solver_.factorize(hessian_);
    if (!project && solver_.info() != Eigen::Success) return false;
    if (solver_.info() != Eigen::Success) {
      // Singular (every eigenvalue of some region clamped): a small Levenberg shift.
      double mean = 0.0;
      for (std::size_t k = 0; k < unknowns(); ++k)
        for (int i = 0; i < 3; ++i) mean += values[diagonal_[k][4 * i]];
      mean /= static_cast<double>(3 * unknowns());
      for (std::size_t k = 0; k < unknowns(); ++k)
        for (int i = 0; i < 3; ++i) values[diagonal_[k][4 * i]] += 1e-8 * mean;
      solver_.factorize(hessian_);
      if (solver_.info() != Eigen::Success) return false;
    }
    const Eigen::VectorXd dx = solver_.solve(-g);
    decrement = -g.dot(dx);
    step.resize(unknowns());
    for (std::size_t k = 0; k < unknowns(); ++k)
      step[k] = dx.segment<3>(static_cast<Eigen::Index>(3 * k));
    // The exact Hessian can be positive definite and still give an ascent on a non-convex
    // patch: only a descent is kept.
    return std::isfinite(decrement) && (project ? decrement >= 0.0 : decrement > 0.0);
  }

  std::array<Vec3, 4> shape_gradients(std::size_t e) const {
    const Eigen::Matrix3d& B = s_.rest_inverse[active_tets_[e]];
    return {-(B.row(0) + B.row(1) + B.row(2)).transpose(), B.row(0).transpose(),
            B.row(1).transpose(), B.row(2).transpose()};
  }
  Eigen::Matrix3d deformation(const std::vector<Vec3>& x, std::size_t e) const {
    const Tet& q = s_.tets.tets[active_tets_[e]];
    Eigen::Matrix3d ds;
    ds << x[q[1]] - x[q[0]], x[q[2]] - x[q[0]], x[q[3]] - x[q[0]];
    return ds * s_.rest_inverse[active_tets_[e]];
  }

  const ElasticReference::State& s_;
  std::vector<std::uint32_t> free_vertices_, free_index_, active_tets_;
  SparseMatrix hessian_;
  std::vector<int> scatter_;
  std::vector<std::array<int, 9>> diagonal_;
  // CHOLMOD's supernodal factorisation (SuiteSparse): a tenth of the time of Eigen's
  // simplicial one on a limb's 10^4 unknowns; deterministic (one thread of BLAS).
  Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> solver_;
  std::vector<Matrix12> element_hessian_;
  std::vector<Vector12> element_gradient_;
  std::vector<double> element_energy_;
};

// Whether the clip moves a joint: the child's placement relative to the parent's differs
// from the bind pose's in some pose.
std::vector<bool> moving_joints(const Rig& rig, std::span<const Pose> poses) {
  std::vector<bool> moving(rig.joints.size(), false);
  for (const Pose& pose : poses) {
    const std::vector<Mat34> skinning = rig.skeleton.skinning_matrices(pose);
    for (std::size_t j = 0; j < rig.joints.size(); ++j) {
      const Mat34& p = skinning[rig.joints[j].parent_bone];
      const Mat34& c = skinning[rig.joints[j].child_bone];
      const Eigen::Matrix3d relative = p.leftCols<3>().transpose() * c.leftCols<3>();
      const Vec3 offset = p.leftCols<3>().transpose() * (c.col(3) - p.col(3));
      if ((relative - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
          offset.norm() > 1e-9 * rig.limb_radius)
        moving[j] = true;
    }
  }
  return moving;
}

}  // namespace

std::vector<ElasticFrame> ElasticReference::solve(std::span<const Pose> poses,
                                                  const std::function<void()>& check_stop) const {
  const State& s = *state_;
  const Rig& rig = s.rig;
  const std::size_t nv = s.tets.vertices.size(), nt = s.tets.tets.size();
  const std::vector<Vec3>& rest = s.tets.vertices;
  const double energy_scale = s.material.mu * s.total_volume;

  // The unknowns: tissue near a joint the clip moves. Everything else is placed each step
  // by its bone (cores) or its nearest skin vertex's blend (rigid where the weights are one).
  const std::vector<bool> moving = moving_joints(rig, poses);
  std::vector<std::uint32_t> free_vertices;
  for (std::uint32_t i = 0; i < nv; ++i) {
    if (s.core_bone[i] != kFree) continue;
    for (std::size_t j = 0; j < rig.joints.size(); ++j) {
      const Joint& joint = rig.joints[j];
      if (moving[j] && (rest[i] - joint.centre).norm() <=
                           s.options.solve_reach * (joint.bind_radius + joint.region_half_width)) {
        free_vertices.push_back(i);
        break;
      }
    }
  }
  NewtonSystem system(s, std::move(free_vertices));

  std::vector<Vec3> x = rest;  // current tet-vertex positions
  Pose previous = Pose::identity(rig.skeleton.bone_count());
  std::vector<Mat34> previous_skinning = rig.skeleton.skinning_matrices(previous);
  std::vector<ElasticFrame> frames;
  frames.reserve(poses.size());

  auto blended = [&](std::span<const Mat34> skinning, std::uint32_t v) {
    return LinearBlendSkinning::blended_matrix(rig.weights.of(s.nearest_surface[v]), skinning);
  };
  // Moves every tet vertex from `from` to `to`: cores rigidly with their bone, prescribed
  // tissue to its blend, free tissue by the change of its blend (exact for a rigid motion).
  auto warm_start = [&](std::span<const Mat34> from, std::span<const Mat34> to,
                        std::vector<Vec3>& positions) {
    tbb::parallel_for(std::size_t{0}, nv, [&](std::size_t i) {
      const auto v = static_cast<std::uint32_t>(i);
      if (s.core_bone[i] != kFree)
        positions[i] = to[s.core_bone[i]] * rest[i].homogeneous();
      else if (!system.is_free(v))
        positions[i] = blended(to, v) * rest[i].homogeneous();
      else
        positions[i] += (blended(to, v) - blended(from, v)) * rest[i].homogeneous();
    });
  };
  // Newton at the current placement; returns whether it converged.
  std::vector<Vec3> step, trial;
  auto minimise = [&](const std::vector<Plane>& planes, double tolerance, ElasticFrame& frame) {
    if (system.unknowns() == 0) {
      frame.residual = 0.0;
      return true;
    }
    bool near = false;  // the last decrement was small: try the exact Hessian
    for (unsigned it = 0; it < s.options.max_iterations; ++it) {
      if (check_stop) check_stop();
      double decrement = 0.0;
      if (!system.direction(x, planes, step, decrement, near)) return false;
      near = 0.5 * decrement / energy_scale < 1e-6;
      ++frame.iterations;
      frame.residual = 0.5 * std::max(decrement, 0.0) / energy_scale;
      if (frame.residual < tolerance) return true;
      // Backtracking (Armijo) on the total energy; an inverted tet's is infinite.
      const double start = system.energy(x, planes);
      bool accepted = false;
      for (double alpha = 1.0; alpha > 1e-10; alpha *= 0.5) {
        trial = x;
        for (std::size_t k = 0; k < system.unknowns(); ++k)
          trial[system.free_vertices()[k]] += alpha * step[k];
        if (system.energy(trial, planes) <= start - 1e-4 * alpha * decrement) {
          accepted = true;
          break;
        }
      }
      if (!accepted) return false;
      std::swap(x, trial);
    }
    return false;
  };

  // Once a pose is out of reach, the poses after it (further along the same bend, as a rule)
  // get one try each, without halving: they would spend the budget failing the same way.
  bool out_of_reach = false;
  for (const Pose& pose : poses) {
    ElasticFrame frame;
    double largest = 0.0;
    for (std::size_t b = 0; b < pose.local.size(); ++b)
      largest = std::max(largest, rotation_angle_deg(previous.local[b], pose.local[b]));
    const double base = s.options.max_step_deg > 0.0
                            ? std::min(1.0, s.options.max_step_deg / std::max(largest, 1e-300))
                            : 1.0;
    // Fractions of the way from `previous` to `pose`: each step starts where the last
    // converged; a step that fails is retried at half the size from there.
    double reached = 0.0, fraction = base;
    bool converged = true;
    std::vector<Vec3> saved;
    while (reached < 1.0) {
      if (check_stop) check_stop();
      const double target = std::min(1.0, reached + fraction);
      const bool last = target >= 1.0;
      const std::vector<Mat34> skinning =
          last ? rig.skeleton.skinning_matrices(pose)
               : rig.skeleton.skinning_matrices(interpolate(previous, pose, target));
      saved = x;
      warm_start(previous_skinning, skinning, x);
      const std::vector<Plane> planes = s.planes(skinning);
      const bool ok =
          system.feasible(x) &&
          minimise(planes, last ? s.options.tolerance : s.options.step_tolerance, frame);
      if (ok) {
        reached = target;
        previous_skinning = skinning;
        fraction = std::min(base, 2.0 * fraction);
        continue;
      }
      x = saved;
      fraction *= 0.5;
      // After six halvings (a 64th of the step: 0.16 degrees of a 10-degree one), or past
      // its share of iterations, this pose is out of the solver's reach (the soft joint
      // kinks): it gives up rather than eat the budget.
      if (out_of_reach || fraction < base / 64.0 ||
          frame.iterations > 16 * s.options.max_iterations) {
        // Give up on this pose: keep the last converged shape, placed by this pose's bones.
        warm_start(previous_skinning, rig.skeleton.skinning_matrices(pose), x);
        previous_skinning = rig.skeleton.skinning_matrices(pose);
        converged = false;
        out_of_reach = true;
        // Not converged, whatever the last decrement said (0 if no iteration ran).
        frame.residual = std::max(frame.residual, 1.0);
        break;
      }
    }
    frame.converged = converged && frame.residual < s.options.tolerance;
    if (frame.converged) out_of_reach = false;
    previous = pose;

    frame.positions.resize(rig.bind_mesh.vertex_count());
    if (s.surface_is_tet_boundary) {
      std::copy(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(frame.positions.size()),
                frame.positions.begin());
    } else {
      for (std::size_t v = 0; v < frame.positions.size(); ++v) {
        const Tet& q = s.embedding_tet[v];
        const Eigen::Vector4d& b = s.embedding[v];
        frame.positions[v] = b[0] * x[q[0]] + b[1] * x[q[1]] + b[2] * x[q[2]] + b[3] * x[q[3]];
      }
      s.project_surface_vertices(s.planes(previous_skinning), s.options.contact_gap * s.scale,
                                 frame.positions);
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
