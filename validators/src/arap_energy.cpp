#include "arap_energy.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/SVD>
#include <algorithm>
#include <map>
#include <utility>

namespace ccm::validators::detail {
namespace {

// cot of the angle at `o` in the triangle (a, b, o).
double cot_at(const Vec3& o, const Vec3& a, const Vec3& b) {
  const Vec3 u = a - o, v = b - o;
  const double s = u.cross(v).norm();
  return s > 0.0 ? u.dot(v) / s : 0.0;  // degenerate corner: no contribution
}

}  // namespace

ArapEnergy::ArapEnergy(const Mesh& bind) : bind_(bind.positions) {
  // Edge weight 0.5 (cot alpha + cot beta), clamped at zero as CGAL's ORIGINAL_ARAP does.
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> weight;
  for (const Triangle& t : bind.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3], o = t[(k + 2) % 3];
      weight[{std::min(a, b), std::max(a, b)}] +=
          0.5 * cot_at(bind.positions[o], bind.positions[a], bind.positions[b]);
    }
  std::vector<std::vector<Spoke>> rows(bind.positions.size());
  for (const auto& [edge, w] : weight) {
    const double clamped = std::max(w, 0.0);
    rows[edge.first].push_back({edge.second, clamped});
    rows[edge.second].push_back({edge.first, clamped});
    scale_ +=
        2.0 * clamped * (bind.positions[edge.first] - bind.positions[edge.second]).squaredNorm();
  }
  offsets_.push_back(0);
  for (const auto& row : rows) {
    spokes_.insert(spokes_.end(), row.begin(), row.end());
    offsets_.push_back(static_cast<std::uint32_t>(spokes_.size()));
  }
}

double ArapEnergy::operator()(std::span<const Vec3> deformed) const {
  // Per-vertex terms in parallel, summed in vertex order: the same sum at any thread count.
  const std::size_t n = offsets_.size() - 1;
  std::vector<double> terms(n, 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t i = range.begin(); i != range.end(); ++i)
                        terms[i] = vertex_term(i, deformed);
                    });
  double energy = 0.0;
  for (const double t : terms) energy += t;
  return energy;
}

double ArapEnergy::partial(std::span<const std::uint32_t> vertices,
                           std::span<const Vec3> deformed) const {
  std::vector<double> terms(vertices.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertices.size(), 256),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      for (std::size_t k = range.begin(); k != range.end(); ++k)
                        terms[k] = vertex_term(vertices[k], deformed);
                    });
  double energy = 0.0;
  for (const double t : terms) energy += t;
  return energy;
}

double ArapEnergy::vertex_term(std::size_t i, std::span<const Vec3> deformed) const {
  double energy = 0.0;
  {
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::uint32_t s = offsets_[i]; s < offsets_[i + 1]; ++s) {
      const Spoke& sp = spokes_[s];
      covariance += sp.w * (bind_[i] - bind_[sp.j]) * (deformed[i] - deformed[sp.j]).transpose();
    }
    // Best rotation R = V U^T from the SVD of the covariance, reflection removed.
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance,
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d v = svd.matrixV();
    Eigen::Matrix3d rotation = v * svd.matrixU().transpose();
    if (rotation.determinant() < 0.0) {
      v.col(2) = -v.col(2);
      rotation = v * svd.matrixU().transpose();
    }
    for (std::uint32_t s = offsets_[i]; s < offsets_[i + 1]; ++s) {
      const Spoke& sp = spokes_[s];
      energy +=
          sp.w *
          ((deformed[i] - deformed[sp.j]) - rotation * (bind_[i] - bind_[sp.j])).squaredNorm();
    }
  }
  return energy;
}

}  // namespace ccm::validators::detail
