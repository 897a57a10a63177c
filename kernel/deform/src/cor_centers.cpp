#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <ccm/core/errors.hpp>
#include <ccm/deform/cor_centers.hpp>
#include <cmath>
#include <map>
#include <unordered_map>
#include <utility>

namespace ccm {
namespace {

// A sparse weight row sorted by bone.
using Row = std::vector<Influence>;

Row sorted_row(std::span<const Influence> influences) {
  Row row(influences.begin(), influences.end());
  std::sort(row.begin(), row.end(),
            [](const Influence& a, const Influence& b) { return a.bone < b.bone; });
  return row;
}

// a * x + b * y + c * z on sparse rows (the linear interpolation of weights over a triangle).
Row combine(const Row& a, double x, const Row& b, double y, const Row& c, double z) {
  std::map<std::uint32_t, double> sum;
  for (const Influence& i : a) sum[i.bone] += x * i.weight;
  for (const Influence& i : b) sum[i.bone] += y * i.weight;
  for (const Influence& i : c) sum[i.bone] += z * i.weight;
  Row row;
  for (const auto& [bone, weight] : sum)
    if (weight > 0.0) row.push_back({bone, weight});
  return row;
}

// The largest per-bone weight difference between two sorted rows.
double row_distance(const Row& a, const Row& b) {
  std::map<std::uint32_t, double> diff;
  for (const Influence& i : a) diff[i.bone] += i.weight;
  for (const Influence& i : b) diff[i.bone] -= i.weight;
  double largest = 0.0;
  for (const auto& entry : diff) largest = std::max(largest, std::abs(entry.second));
  return largest;
}

// One integration element: a triangle or a piece of one.
struct Element {
  Vec3 centroid;
  double area;
  Row weights;  // mean of the corners' weights
};

void add_elements(const Vec3& a, const Vec3& b, const Vec3& c, const Row& wa, const Row& wb,
                  const Row& wc, double threshold, int depth, std::vector<Element>& out) {
  const bool split =
      threshold > 0.0 && depth < CorParams::kMaxSubdivisionDepth &&
      std::max({row_distance(wa, wb), row_distance(wb, wc), row_distance(wc, wa)}) > threshold;
  if (!split) {
    const double third = 1.0 / 3.0;
    out.push_back({(a + b + c) * third, 0.5 * (b - a).cross(c - a).norm(),
                   combine(wa, third, wb, third, wc, third)});
    return;
  }
  const Vec3 ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
  const Row wab = combine(wa, 0.5, wb, 0.5, wc, 0.0);
  const Row wbc = combine(wa, 0.0, wb, 0.5, wc, 0.5);
  const Row wca = combine(wa, 0.5, wb, 0.0, wc, 0.5);
  add_elements(a, ab, ca, wa, wab, wca, threshold, depth + 1, out);
  add_elements(ab, b, bc, wab, wb, wbc, threshold, depth + 1, out);
  add_elements(ca, bc, c, wca, wbc, wc, threshold, depth + 1, out);
  add_elements(ab, bc, ca, wab, wbc, wca, threshold, depth + 1, out);
}

// The elements carrying both bones of one pair, as flat arrays for the inner loop.
struct Bucket {
  std::vector<double> wj, wk, area;
  std::vector<Vec3> area_centroid;  // A_t c_t
};

using PairKey = std::pair<std::uint32_t, std::uint32_t>;

struct RowHash {
  std::size_t operator()(const Row& row) const {
    std::size_t h = row.size();
    for (const Influence& i : row)
      h = h * 1000003u ^ (i.bone + 0x9e3779b97f4a7c15ull * std::bit_cast<std::uint64_t>(i.weight));
    return h;
  }
};
struct RowEqual {
  bool operator()(const Row& a, const Row& b) const {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k].bone != b[k].bone ||
          std::bit_cast<std::uint64_t>(a[k].weight) != std::bit_cast<std::uint64_t>(b[k].weight))
        return false;
    return true;
  }
};

}  // namespace

double cor_similarity(std::span<const Influence> p, std::span<const Influence> v, double sigma) {
  const double inv_sigma2 = 1.0 / (sigma * sigma);
  auto weight_of = [](std::span<const Influence> row, std::uint32_t bone) {
    for (const Influence& i : row)
      if (i.bone == bone) return i.weight;
    return 0.0;
  };
  double s = 0.0;
  for (std::size_t a = 0; a < p.size(); ++a)
    for (std::size_t b = a + 1; b < p.size(); ++b) {
      const double pj = p[a].weight, pk = p[b].weight;
      const double vj = weight_of(v, p[a].bone), vk = weight_of(v, p[b].bone);
      const double d = pj * vk - pk * vj;
      s += pj * pk * vj * vk * std::exp(-d * d * inv_sigma2);
    }
  return s;
}

CorCenters compute_cor_centers(const Mesh& mesh, const SkinWeights& weights,
                               const CorParams& params) {
  if (!(params.sigma > 0.0) || !std::isfinite(params.sigma))
    throw InputError(fmt::format("cor: sigma must be positive, got {}", params.sigma));
  if (!(params.subdivision_threshold >= 0.0) || !std::isfinite(params.subdivision_threshold))
    throw InputError(fmt::format("cor: subdivision_threshold must be >= 0, got {}",
                                 params.subdivision_threshold));
  const std::size_t n = mesh.vertex_count();
  CorCenters result;
  result.centers = mesh.positions;

  // Distinct rows of the vertices with two or more influences.
  std::unordered_map<Row, std::uint32_t, RowHash, RowEqual> row_ids;
  std::vector<Row> rows;
  std::vector<std::uint32_t> row_of(n, 0xffffffffu);
  for (std::size_t v = 0; v < n; ++v) {
    if (weights.of(v).size() < 2) continue;
    ++result.multi_influence_vertices;
    Row row = sorted_row(weights.of(v));
    const auto [it, added] = row_ids.try_emplace(row, static_cast<std::uint32_t>(rows.size()));
    if (added) rows.push_back(std::move(row));
    row_of[v] = it->second;
  }
  result.distinct_rows = rows.size();
  if (rows.empty()) return result;

  // The integration elements, bucketed by bone pair (std::map: a deterministic order).
  std::map<PairKey, Bucket> buckets;
  std::vector<Element> elements;
  for (const Triangle& t : mesh.triangles) {
    elements.clear();
    add_elements(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]],
                 sorted_row(weights.of(t[0])), sorted_row(weights.of(t[1])),
                 sorted_row(weights.of(t[2])), params.subdivision_threshold, 0, elements);
    result.integration_elements += elements.size();
    for (const Element& e : elements)
      for (std::size_t a = 0; a < e.weights.size(); ++a)
        for (std::size_t b = a + 1; b < e.weights.size(); ++b) {
          Bucket& bucket = buckets[{e.weights[a].bone, e.weights[b].bone}];
          bucket.wj.push_back(e.weights[a].weight);
          bucket.wk.push_back(e.weights[b].weight);
          bucket.area.push_back(e.area);
          bucket.area_centroid.push_back(e.area * e.centroid);
        }
  }

  // Each row's integral, in parallel over rows; within a row the pairs in bone order and the
  // elements in bucket order, so the bits do not depend on the thread count.
  const double inv_sigma2 = 1.0 / (params.sigma * params.sigma);
  std::vector<Vec3> row_center(rows.size());
  std::vector<std::uint8_t> row_found(rows.size(), 0);
  std::vector<std::size_t> evaluated(rows.size(), 0), skipped(rows.size(), 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows.size(), 1), [&](const auto& range) {
    for (std::size_t r = range.begin(); r != range.end(); ++r) {
      const Row& row = rows[r];
      Vec3 numerator = Vec3::Zero();
      double denominator = 0.0;
      for (std::size_t a = 0; a < row.size(); ++a)
        for (std::size_t b = a + 1; b < row.size(); ++b) {
          const auto found = buckets.find({row[a].bone, row[b].bone});
          if (found == buckets.end()) continue;
          const Bucket& bucket = found->second;
          const double pj = row[a].weight, pk = row[b].weight;
          for (std::size_t e = 0; e < bucket.wj.size(); ++e) {
            const double d = pj * bucket.wk[e] - pk * bucket.wj[e];
            const double exponent = d * d * inv_sigma2;
            if (exponent > kCorExponentCutoff) {
              ++skipped[r];
              continue;
            }
            ++evaluated[r];
            const double s = pj * pk * bucket.wj[e] * bucket.wk[e] * std::exp(-exponent);
            numerator += s * bucket.area_centroid[e];
            denominator += s * bucket.area[e];
          }
        }
      if (denominator > 0.0) {
        row_center[r] = numerator / denominator;
        row_found[r] = 1;
      }
    }
  });
  for (std::size_t r = 0; r < rows.size(); ++r) {
    result.terms_evaluated += evaluated[r];
    result.terms_below_cutoff += skipped[r];
    if (!row_found[r]) ++result.rows_without_similar;
  }
  for (std::size_t v = 0; v < n; ++v)
    if (row_of[v] != 0xffffffffu && row_found[row_of[v]]) result.centers[v] = row_center[row_of[v]];
  return result;
}

}  // namespace ccm
