// ElasticReference's solve: load steps from the previous pose, each a projective-dynamics
// loop (local step per tet, global prefactored solve, contact projection) accelerated by
// Anderson; then the embedded surface. The set-up is in elastic_model.cpp, the contact
// constraints in elastic_contact.cpp.
#include <tbb/parallel_for.h>

#include <Eigen/SVD>
#include <algorithm>
#include <ccm/deform/lbs.hpp>
#include <cmath>

#include "elastic_state.hpp"

namespace ccm::validators {
namespace {

using elastic::kFree;
using elastic::Plane;
using elastic::Tet;
constexpr std::size_t kHistory = 5;  // Anderson acceleration: iterates remembered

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

}  // namespace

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
std::vector<ElasticReference::Embedding> ElasticReference::surface_embedding() const {
  const State& s = *state_;
  std::vector<Embedding> out;
  out.reserve(s.embedding.size());
  for (std::size_t v = 0; v < s.embedding.size(); ++v) {
    const auto& t = s.embedding_tet[v];
    out.push_back({{s.tets.vertices[t[0]], s.tets.vertices[t[1]], s.tets.vertices[t[2]],
                    s.tets.vertices[t[3]]},
                   s.embedding[v]});
  }
  return out;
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
      s.project_tet_vertices(planes, gap, x);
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
          s.project_tet_vertices(planes, gap, x);  // x: the contact-feasible targets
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
        s.project_tet_vertices(planes, gap, x);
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
    s.project_surface_vertices(s.planes(previous_skinning), gap, frame.positions);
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
