// Direct Delta Mush's binding: the smoothed, sparse Omega_ij of ddm.hpp.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/core/mesh_edges.hpp>
#include <ccm/deform/ddm.hpp>
#include <cmath>
#include <optional>

namespace ccm {
namespace {

using Columns = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;

// x -> (I + step D^-1 L)^-p x for the columns of a dense matrix: p solves of the symmetric
// positive definite system K y = D x, K = D + step L, L = D - A, A the uniform adjacency (each
// edge weight 1), D the degrees (an isolated vertex gets D = K = 1 and stays as it is).
//
// Each solve is a Chebyshev iteration preconditioned by D, started from x. The spectrum of
// D^-1 K = (1 + step) I - step D^-1 A lies in [1, 1 + 2 step] (D^-1 A's eigenvalues lie in
// [-1, 1]) for every mesh, so the iteration needs no inner products and its error falls by
// rho = (sqrt(k) - 1) / (sqrt(k) + 1), k = 1 + 2 step, per step: the count for a relative
// error below 1e-9 (five orders below omega_threshold's default) is fixed in advance. A
// sparse LDLT factor of a limb fills in along the tube (about rings x segments^2 entries;
// 73 s at 100k vertices on the shared machine, hopeless at 1M); this
// costs p x iterations x (edges + vertices) per column and runs row-parallel, each row's
// arithmetic fixed, so the bits do not depend on the thread count.
class Smoother {
 public:
  Smoother(const Mesh& mesh, double step, int steps) : step_(step), steps_(steps) {
    const std::size_t n = mesh.vertex_count();
    std::vector<std::uint32_t> count(n + 1, 0);
    const std::vector<MeshEdge> edges = mesh_edges(mesh.triangles);
    for (const MeshEdge& e : edges)
      if (e.a != e.b) ++count[e.a + 1], ++count[e.b + 1];
    for (std::size_t v = 0; v < n; ++v) count[v + 1] += count[v];
    offsets_ = count;
    neighbours_.resize(offsets_.back());
    std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (const MeshEdge& e : edges)
      if (e.a != e.b) neighbours_[fill[e.a]++] = e.b, neighbours_[fill[e.b]++] = e.a;
    degree_.resize(n);
    diagonal_.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
      const double d = static_cast<double>(offsets_[v + 1] - offsets_[v]);
      degree_[v] = d > 0.0 ? d : 1.0;
      diagonal_[v] = d > 0.0 ? (1.0 + step) * d : 1.0;
    }
    const double kappa = 1.0 + 2.0 * step;
    const double rho = (std::sqrt(kappa) - 1.0) / (std::sqrt(kappa) + 1.0);
    iterations_ = rho > 0.0 ? static_cast<int>(std::ceil(std::log(0.5e-9) / std::log(rho))) : 1;
    iterations_ = std::clamp(iterations_, 1, 400);
  }

  // Smooths every column of `x`, copied row-major so that one pass over the adjacency serves
  // all of them.
  void smooth(Columns& x) const {
    const std::size_t n = degree_.size(), m = static_cast<std::size_t>(x.cols());
    std::vector<double> y(n * m), b(n * m), r(n * m), p(n * m), kp(n * m);
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t c = 0; c < m; ++c)
        y[v * m + c] = x(static_cast<Eigen::Index>(v), static_cast<Eigen::Index>(c));
    const double d = 1.0 + step_, half_width = step_;  // the spectrum's centre and half-width
    for (int s = 0; s < steps_; ++s) {
      // b = D x_prev, y = x_prev, r = b - K y.
      for_rows([&](std::size_t v) {
        for (std::size_t c = 0; c < m; ++c) b[v * m + c] = degree_[v] * y[v * m + c];
      });
      apply(y, kp, m);
      for_rows([&](std::size_t v) {
        for (std::size_t c = 0; c < m; ++c) r[v * m + c] = b[v * m + c] - kp[v * m + c];
      });
      double alpha = 0.0, beta = 0.0;
      for (int it = 0; it < iterations_; ++it) {
        // Chebyshev's recurrence (Saad, Iterative Methods, alg. 12.1 in the form of Gutknecht
        // and Roellin): alpha_0 = 1 / d, then beta = (c alpha / 2)^2 (half that at step 1).
        if (it == 0) {
          alpha = 1.0 / d;
        } else {
          beta = it == 1 ? 0.5 * (half_width * alpha) * (half_width * alpha)
                         : (0.5 * half_width * alpha) * (0.5 * half_width * alpha);
          alpha = 1.0 / (d - beta / alpha);
        }
        const bool first = it == 0;
        const double a = alpha, bt = beta;
        for_rows([&](std::size_t v) {
          const double inv = 1.0 / degree_[v];
          for (std::size_t c = 0; c < m; ++c) {
            const std::size_t i = v * m + c;
            p[i] = first ? r[i] * inv : r[i] * inv + bt * p[i];
            y[i] += a * p[i];
          }
        });
        apply(p, kp, m);
        for_rows([&](std::size_t v) {
          for (std::size_t c = 0; c < m; ++c) r[v * m + c] -= a * kp[v * m + c];
        });
      }
    }
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t c = 0; c < m; ++c)
        x(static_cast<Eigen::Index>(v), static_cast<Eigen::Index>(c)) = y[v * m + c];
  }

 private:
  template <class Row>
  void for_rows(const Row& row) const {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, degree_.size(), 4096),
                      [&](const auto& range) {
                        for (std::size_t v = range.begin(); v != range.end(); ++v) row(v);
                      });
  }
  // out = K in: (1 + step) d_v in_v - step sum over neighbours.
  void apply(const std::vector<double>& in, std::vector<double>& out, std::size_t m) const {
    for_rows([&](std::size_t v) {
      for (std::size_t c = 0; c < m; ++c) {
        double sum = 0.0;
        for (std::uint32_t k = offsets_[v]; k != offsets_[v + 1]; ++k)
          sum += in[neighbours_[k] * m + c];
        out[v * m + c] = diagonal_[v] * in[v * m + c] - step_ * sum;
      }
    });
  }

  double step_;
  int steps_;
  int iterations_ = 1;
  std::vector<std::uint32_t> offsets_, neighbours_;
  std::vector<double> degree_, diagonal_;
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
