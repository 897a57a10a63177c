// Direct Delta Mush's binding: the smoothed, sparse Omega_ij of ddm.hpp.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <ccm/core/errors.hpp>
#include <ccm/core/mesh_edges.hpp>
#include <ccm/deform/ddm.hpp>
#include <cmath>
#include <optional>

namespace ccm {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Columns = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;

// x -> (I + step D^-1 L)^-p x for columns of a dense matrix: p solves of the symmetric
// system (D + step L) y = D x with one LDLT factor. L = D - A, A the uniform adjacency (each
// edge weight 1), D the degrees (1 for an isolated vertex, which then stays as it is).
class Smoother {
 public:
  Smoother(const Mesh& mesh, double step, int iterations) : iterations_(iterations) {
    const std::size_t n = mesh.vertex_count();
    degree_.setZero(static_cast<Eigen::Index>(n));
    std::vector<Eigen::Triplet<double>> triplets;
    for (const MeshEdge& e : mesh_edges(mesh.triangles)) {
      if (e.a == e.b) continue;
      degree_[e.a] += 1.0, degree_[e.b] += 1.0;
      triplets.emplace_back(e.a, e.b, -step);
      triplets.emplace_back(e.b, e.a, -step);
    }
    for (Eigen::Index v = 0; v < degree_.size(); ++v) {
      // The diagonal of D + step (D - A) is (1 + step) d_v; an isolated vertex (d_v = 0) gets
      // d_v = 1 and diagonal 1, so it stays where it is.
      const bool isolated = degree_[v] == 0.0;
      if (isolated) degree_[v] = 1.0;
      triplets.emplace_back(v, v, isolated ? 1.0 : (1.0 + step) * degree_[v]);
    }
    system_.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    system_.setFromTriplets(triplets.begin(), triplets.end());
    solver_.compute(system_);
    if (solver_.info() != Eigen::Success)
      throw LogicError("ddm: the smoothing system (D + lambda L) did not factor");
  }

  // Smooths every column in parallel (each column's p solves run alone: the same bits
  // whatever the thread count).
  void smooth(Columns& x) const {
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, x.cols(), 1), [&](const auto& range) {
      Eigen::VectorXd column, rhs;
      for (Eigen::Index c = range.begin(); c != range.end(); ++c) {
        column = x.col(c);
        for (int it = 0; it < iterations_; ++it) {
          rhs = degree_.cwiseProduct(column);  // a separate vector: solve() must not alias
          column = solver_.solve(rhs);
        }
        x.col(c) = column;
      }
    });
  }

 private:
  int iterations_;
  Eigen::VectorXd degree_;
  SparseMatrix system_;
  Eigen::SimplicialLDLT<SparseMatrix> solver_;
};

// The ten distinct entries of [u; 1][u; 1]^T: the weight entry, the translation column, the
// upper 3x3 block.
constexpr int kMomentColumns = 10;

void fill_moment_columns(const Mesh& mesh, const SkinWeights& weights, std::uint32_t bone,
                         Columns& x) {
  x.setZero();
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    double w = 0.0;
    for (const Influence& i : weights.of(v))
      if (i.bone == bone) w = i.weight;
    if (w == 0.0) continue;
    const Vec3& u = mesh.positions[v];
    const auto r = static_cast<Eigen::Index>(v);
    x(r, 0) = w;
    x(r, 1) = w * u.x(), x(r, 2) = w * u.y(), x(r, 3) = w * u.z();
    x(r, 4) = w * u.x() * u.x(), x(r, 5) = w * u.x() * u.y(), x(r, 6) = w * u.x() * u.z();
    x(r, 7) = w * u.y() * u.y(), x(r, 8) = w * u.y() * u.z(), x(r, 9) = w * u.z() * u.z();
  }
}

DirectDeltaMush::OmegaEntry& operator+=(DirectDeltaMush::OmegaEntry& a,
                                        const DirectDeltaMush::OmegaEntry& b) {
  a.weight += b.weight;
  for (int k = 0; k < 3; ++k) a.p[k] += b.p[k];
  for (int k = 0; k < 6; ++k) a.moment[k] += b.moment[k];
  return a;
}

}  // namespace

void validate_ddm_params(const DdmParams& params) {
  if (params.iterations < 1 || params.iterations > 1000)
    throw InputError(
        fmt::format("ddm: iterations (p) must be in [1, 1000], got {}", params.iterations));
  if (!(params.lambda >= 0.0) || !std::isfinite(params.lambda))
    throw InputError(fmt::format("ddm: lambda must be >= 0, got {}", params.lambda));
  if (!(params.kappa >= 0.0) || !(params.kappa <= params.lambda))
    throw InputError(
        fmt::format("ddm: kappa must be in [0, lambda = {}], got {}", params.lambda, params.kappa));
  if (!(params.alpha >= 0.0) || !(params.alpha < 1.0))
    throw InputError(fmt::format("ddm: alpha must be in [0, 1), got {}", params.alpha));
  if (!(params.omega_threshold >= 0.0) || !(params.omega_threshold <= 0.1))
    throw InputError(
        fmt::format("ddm: omega_threshold must be in [0, 0.1], got {}", params.omega_threshold));
}

DirectDeltaMush::DirectDeltaMush(const Rig& rig, const DdmParams& params) : Deformer(rig) {
  validate_ddm_params(params);
  const Mesh& mesh = rig.bind_mesh;
  const SkinWeights& weights = rig.weights;
  const std::size_t n = mesh.vertex_count();
  const auto rows = static_cast<Eigen::Index>(n);
  const std::optional<Smoother> moments =
      params.lambda > 0.0
          ? std::optional<Smoother>(std::in_place, mesh, params.lambda, params.iterations)
          : std::nullopt;
  const bool variant = params.alpha > 0.0;
  std::optional<Smoother> kappa_smoother;
  if (variant && params.kappa > 0.0) kappa_smoother.emplace(mesh, params.kappa, params.iterations);

  // The smoothed positions p_i = sum_k B_ik u_k (the translation variant's centre).
  Columns smoothed(rows, 3);
  if (variant) {
    for (std::size_t v = 0; v < n; ++v)
      smoothed.row(static_cast<Eigen::Index>(v)) = mesh.positions[v];
    if (moments) moments->smooth(smoothed);
  }

  // Which bones carry weight at all (the others have Omega = 0 everywhere).
  std::vector<std::uint8_t> used(weights.bone_count(), 0);
  for (const Influence& i : weights.influences()) used[i.bone] = 1;

  // Per bone: Omega_ij for every vertex, the kept ones collected, the dropped ones summed.
  std::vector<std::vector<std::pair<std::uint32_t, OmegaEntry>>> kept(weights.bone_count());
  std::vector<OmegaEntry> dropped(n, OmegaEntry{0.0, {0, 0, 0}, {0, 0, 0, 0, 0, 0}, 0});
  Columns x(rows, kMomentColumns);
  Columns w_prime(rows, 1);
  for (std::uint32_t bone = 0; bone < weights.bone_count(); ++bone) {
    if (!used[bone]) continue;
    fill_moment_columns(mesh, weights, bone, x);
    if (variant) {
      w_prime = x.col(0);
      if (kappa_smoother) kappa_smoother->smooth(w_prime);
    }
    if (moments) moments->smooth(x);
    for (std::size_t v = 0; v < n; ++v) {
      const auto r = static_cast<Eigen::Index>(v);
      OmegaEntry e{};
      e.bone = bone;
      const double a = 1.0 - params.alpha, b = variant ? params.alpha * w_prime(r, 0) : 0.0;
      e.weight = a * x(r, 0) + b;
      const Eigen::RowVector3d p =
          variant ? Eigen::RowVector3d(smoothed.row(r)) : Eigen::RowVector3d::Zero();
      for (int k = 0; k < 3; ++k) e.p[k] = a * x(r, 1 + k) + b * p[k];
      e.moment[0] = a * x(r, 4) + b * p[0] * p[0];
      e.moment[1] = a * x(r, 5) + b * p[0] * p[1];
      e.moment[2] = a * x(r, 6) + b * p[0] * p[2];
      e.moment[3] = a * x(r, 7) + b * p[1] * p[1];
      e.moment[4] = a * x(r, 8) + b * p[1] * p[2];
      e.moment[5] = a * x(r, 9) + b * p[2] * p[2];
      if (e.weight >= params.omega_threshold && e.weight > 0.0)
        kept[bone].emplace_back(static_cast<std::uint32_t>(v), e);
      else
        dropped[v] += e;
    }
  }

  // Each vertex's kept entries in bone order; the dropped mass goes to its largest one. A
  // vertex with no entry above the threshold (more bones than 1 / threshold) keeps its largest.
  std::vector<std::vector<OmegaEntry>> per_vertex(n);
  for (std::uint32_t bone = 0; bone < weights.bone_count(); ++bone)
    for (const auto& [v, e] : kept[bone]) per_vertex[v].push_back(e);
  kept.clear();
  offsets_.assign(n + 1, 0);
  rigid_bone_.assign(n, 0);
  for (std::size_t v = 0; v < n; ++v) {
    std::vector<OmegaEntry>& list = per_vertex[v];
    if (list.empty())
      list.push_back({0.0, {0, 0, 0}, {0, 0, 0, 0, 0, 0}, weights.dominant(v).bone});
    std::size_t largest = 0;
    for (std::size_t k = 1; k < list.size(); ++k)
      if (list[k].weight > list[largest].weight) largest = k;
    list[largest] += dropped[v];
    if (list.size() == 1) {
      rigid_bone_[v] = list[0].bone;
      ++rigid_vertices_;
    } else {
      entries_.insert(entries_.end(), list.begin(), list.end());
    }
    offsets_[v + 1] = static_cast<std::uint32_t>(entries_.size());
    std::vector<OmegaEntry>().swap(list);
  }
}

std::size_t DirectDeltaMush::omega_bytes() const {
  return entries_.size() * sizeof(OmegaEntry) + offsets_.size() * sizeof(std::uint32_t) +
         rigid_bone_.size() * sizeof(std::uint32_t);
}

}  // namespace ccm
