#pragma once
// The optimized centres of rotation of Le and Hodgins ("Real-time Skeletal Skinning with
// Optimized Centers of Rotation", SIGGRAPH 2016, the precomputation): per vertex i with two
// or more influences,
//   p*_i = sum_t s(w_i, w_t) A_t c_t / sum_t s(w_i, w_t) A_t,
// the similarity-weighted average of the centroids c_t of the triangles (area A_t, weights
// w_t = the mean of their corners' weights), with the similarity
//   s(w_p, w_v) = sum_{j != k} w_pj w_pk w_vj w_vk exp(-(w_pj w_vk - w_pk w_vj)^2 / sigma^2).
// The sum over ordered pairs is twice the sum over j < k; the factor cancels in p*, so only
// j < k is summed.
//
// The naive integral is O(vertices x triangles). What makes it fast, and what is skipped:
// - a vertex with one influence gets no centre (any centre gives the same rigid motion);
// - vertices whose influence rows are identical (same bones, same weight bits) share one
//   centre, computed once (a generated limb has one row per ring);
// - a term is non-zero only when the vertex and the triangle both weight bones j and k, so
//   triangles are bucketed by the unordered bone pairs their mean weights carry and a vertex
//   visits only the buckets of its own pairs: triangles sharing no bone pair are never read;
// - inside a bucket, a term whose exponent exceeds kExponentCutoff (exp(-40) < 5e-18) is
//   scanned but not evaluated: it is below the rounding of the sum's larger terms.
// Cost: O(distinct rows x triangles in their buckets).
#include <ccm/core/mesh.hpp>
#include <ccm/core/skin_weights.hpp>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace ccm {

struct CorParams {
  // The similarity kernel's width (the paper's sigma, 0.1).
  double sigma = 0.1;
  // The paper's optional refinement of the integral: a triangle whose corners' weights differ
  // by more than this (largest per-bone difference along an edge) is split 1:4 at its edge
  // midpoints, weights interpolated linearly, until no edge exceeds it or
  // kMaxSubdivisionDepth is reached. 0 turns it off (the default: generated limbs have fine
  // rings across their blend zones).
  double subdivision_threshold = 0.0;
  static constexpr int kMaxSubdivisionDepth = 6;
};

// Terms with (w_pj w_vk - w_pk w_vj)^2 / sigma^2 above this are not evaluated.
inline constexpr double kCorExponentCutoff = 40.0;

struct CorCenters {
  // One entry per vertex: the centre of rotation; the bind position for a vertex with one
  // influence or with no similar triangle.
  std::vector<Vec3> centers;
  std::size_t multi_influence_vertices = 0;
  std::size_t distinct_rows = 0;         // distinct influence rows among them
  std::size_t integration_elements = 0;  // triangles after the optional subdivision
  std::size_t terms_evaluated = 0;       // (row, bone pair, element) terms with exp evaluated
  std::size_t terms_below_cutoff = 0;    // scanned, exponent beyond kCorExponentCutoff
  std::size_t rows_without_similar = 0;  // rows whose similarity sums to zero: centre = vertex
};

// The similarity s(w_p, w_v) over j < k (half the paper's ordered-pair sum). Both rows sorted
// by bone (as SkinWeights stores them).
double cor_similarity(std::span<const Influence> p, std::span<const Influence> v, double sigma);

// Throws InputError naming the setting when sigma is not positive or the threshold negative.
// Deterministic whatever the thread count (each row's sums run in one fixed order).
CorCenters compute_cor_centers(const Mesh& mesh, const SkinWeights& weights,
                               const CorParams& params);

}  // namespace ccm
