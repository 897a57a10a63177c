// ControlClusterMethod's frame: the cluster vertices by their groups' deformers, the chain
// segments through the knots, then the free vertices on them.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/core/vertex_normals.hpp>
#include <ccm/deform/blend_collapse.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <cmath>

#include "ccm_frames.hpp"

namespace ccm {

using detail::blended_frame;
using detail::blended_rotation;
using detail::RigidFrame;
HermiteSegment ControlClusterMethod::job_segment(const SegmentJob& job,
                                                 std::span<const Vec3> positions) const {
  return cardinal_segment(segment_knots(job.phantom_before ? nullptr : &positions[job.knots[0]],
                                        positions[job.knots[1]], positions[job.knots[2]],
                                        job.phantom_after ? nullptr : &positions[job.knots[3]]),
                          params_.alpha, params_.tension, params_.tangent_rule);
}

void ControlClusterMethod::SegmentColumns::store(std::uint32_t slot,
                                                 const HermiteSegment& segment) const {
  const Vec3* parts[4] = {&segment.start, &segment.start_tangent, &segment.end,
                          &segment.end_tangent};
  for (int p = 0; p < 4; ++p)
    for (int k = 0; k < 3; ++k) data[(3 * p + k) * count + slot] = (*parts[p])[k];
}

Vec3 ControlClusterMethod::SegmentColumns::point(std::uint32_t slot,
                                                 const HermiteBasis& basis) const {
  Vec3 p;
  for (int k = 0; k < 3; ++k)
    p[k] = HermiteSegment::coordinate(basis, column(k)[slot], column(3 + k)[slot],
                                      column(6 + k)[slot], column(9 + k)[slot]);
  return p;
}

Vec3 ControlClusterMethod::rest_point(std::size_t i, const SegmentColumns& segments) const {
  const std::uint32_t first = binding_offsets_[i], last = binding_offsets_[i + 1];
  // In rest space the offsets are already in the bind frame.
  Vec3 sum = Vec3::Zero();
  for (std::uint32_t b = first; b != last; ++b) {
    const FreeBinding& fb = bindings_[b];
    const Vec3 on_chain = segments.point(fb.segment, HermiteBasis::at(fb.u));
    if (fb.offset == kNoOffset)
      sum += on_chain;
    else
      sum += on_chain + detail_offsets_[fb.offset];
  }
  return last - first == 1 ? sum : Vec3(sum / double(last - first));
}

void ControlClusterMethod::place_run(const FreeRun& run, const SegmentColumns& segments,
                                     std::span<const Mat34> rigid,
                                     std::span<const DualQuaternionSkinning::Frame> shared,
                                     std::span<Vec3> out) const {
  // rest_point and the vertex-by-vertex placement below, written over coordinates for a
  // block of the run: the same operations on the same numbers, so the same bits.
  const FreeBinding* bindings = &bindings_[binding_offsets_[run.first]];
  const std::uint32_t slot = bindings[0].segment;
  const double* c[12];
  for (int k = 0; k < 12; ++k) c[k] = segments.column(k) + slot;
  Vec3* const o = out.data() + free_vertices_[run.first];
  const std::size_t n = run.last - run.first;
  constexpr std::size_t kBlock = 64;
  double x[kBlock], y[kBlock], z[kBlock];
  // rest_point of vertex j0 + j of the run, with its sum's start at +0 (0 + a coordinate of
  // -0 is +0).
  const auto point = [&](std::size_t s, double& px, double& py, double& pz) {
    const HermiteBasis h = HermiteBasis::at(bindings[s].u);
    px = 0.0 + HermiteSegment::coordinate(h, c[0][s], c[3][s], c[6][s], c[9][s]);
    py = 0.0 + HermiteSegment::coordinate(h, c[1][s], c[4][s], c[7][s], c[10][s]);
    pz = 0.0 + HermiteSegment::coordinate(h, c[2][s], c[5][s], c[8][s], c[11][s]);
  };
  if (run.frame & kRigidRun) {
    const Mat34& r = rigid[run.frame & ~kRigidRun];
    for (std::size_t j0 = 0; j0 < n; j0 += kBlock) {
      const std::size_t m = std::min(kBlock, n - j0);
      for (std::size_t j = 0; j < m; ++j) point(j0 + j, x[j], y[j], z[j]);
      for (std::size_t j = 0; j < m; ++j)
        o[j0 + j] = r.leftCols<3>() * Vec3(x[j], y[j], z[j]) + r.col(3);
    }
    return;
  }
  const DualQuaternionSkinning::Frame f = shared[run.frame];
  for (std::size_t j0 = 0; j0 < n; j0 += kBlock) {
    const std::size_t m = std::min(kBlock, n - j0);
    for (std::size_t j = 0; j < m; ++j) {
      double px, py, pz;
      point(j0 + j, px, py, pz);
      f.apply(px, py, pz, x[j], y[j], z[j]);
    }
    for (std::size_t j = 0; j < m; ++j) o[j0 + j] = Vec3(x[j], y[j], z[j]);
  }
}

void ControlClusterMethod::place_free_vertices(
    std::size_t first_run, std::size_t last_run, const SegmentColumns& segments,
    std::span<const DualQuaternion> bone_dqs, std::span<const Mat34> rigid,
    std::span<const DualQuaternionSkinning::Frame> shared, std::span<Vec3> out) const {
  const SkinWeights& weights = rig_.weights;
  const bool bone_frame = params_.spline_frame == SplineFrame::kBone;
  const auto place_one = [&](std::size_t i) {
    const std::uint32_t v = free_vertices_[i];
    if (bone_frame) {
      const Vec3 at_rest = rest_point(i, segments);
      const auto influences = weights.of(v);
      if (influences.size() == 1) {
        // One influence: its bone's rigid frame as a matrix (DQS's own shortcut).
        const Mat34& m = rigid[influences[0].bone];
        out[v] = m.leftCols<3>() * at_rest + m.col(3);
      } else {
        out[v] = shared_frame_of_.empty()
                     ? DualQuaternionSkinning::skin_point(influences, bone_dqs.data(), at_rest)
                     : shared[shared_frame_of_[i]].apply(at_rest);
      }
      return;
    }
    const std::uint32_t first = binding_offsets_[i], last = binding_offsets_[i + 1];
    RigidFrame frame;
    if (needs_frame_[i]) frame = blended_rotation(weights.of(v), bone_dqs);
    Vec3 sum = Vec3::Zero();
    for (std::uint32_t b = first; b != last; ++b) {
      const FreeBinding& fb = bindings_[b];
      sum += segments.point(fb.segment, HermiteBasis::at(fb.u));
      if (fb.offset != kNoOffset) sum += frame.rotate(detail_offsets_[fb.offset]);
    }
    out[v] = last - first == 1 ? sum : Vec3(sum / double(last - first));
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(first_run, last_run, 1), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k) {
      const FreeRun& run = free_runs_[k];
      if (run.frame == kGeneralRun)
        for (std::size_t i = run.first; i != run.last; ++i) place_one(i);
      else
        place_run(run, segments, rigid, shared, out);
    }
  });
}

void ControlClusterMethod::place_procedural(std::span<const Mat34> skinning,
                                            std::span<Vec3> out) const {
  const Vec3* bind = rig_.bind_mesh.positions.data();
  const SkinWeights& weights = rig_.weights;
  const double push = bulge_.push(joint_bend_angle(rig_.joints[bulge_joint_], skinning));
  // With no push (no bulge, or the bind pose) a vertex's offset along its normal is a zero
  // of either sign, and adding it to the LBS position changes no bit unless a coordinate is
  // -0 (which may become +0), provided the normal is finite: it is while the bind normals
  // are unit or zero (procedural_normals_bounded_) and every skinning matrix entry is below
  // 1e100 in magnitude (cofactors below 1e201). Then the normal is not formed at all.
  bool no_push = push == 0.0 && procedural_normals_bounded_;
  for (const Mat34& s : skinning) no_push = no_push && (s.array().abs() <= 1e100).all();
  const auto negative_zero = [](const Vec3& x) {
    for (int k = 0; k < 3; ++k)
      if (x[k] == 0.0 && std::signbit(x[k])) return true;
    return false;
  };
  // A vertex on one bone with weight 1 has that bone's matrix (1 * S is S to the bit), so
  // its normals' cofactor matrix is formed once per bone, not per vertex.
  std::vector<Eigen::Matrix3d> bone_normal_matrix;
  if (!no_push)
    for (const Mat34& s : skinning) bone_normal_matrix.push_back(normal_matrix(s));
  // Vertex i of the cluster with its push.
  const auto place = [&](std::size_t i) {
    const std::uint32_t v = procedural_vertices_[i];
    const auto influences = weights.of(v);
    const double offset = push * procedural_weights_[i];
    if (influences.size() == 1 && influences[0].weight == 1.0) {
      const Mat34& m = skinning[influences[0].bone];
      const Eigen::Matrix3d normals =
          no_push ? normal_matrix(m) : bone_normal_matrix[influences[0].bone];
      out[v] = m.leftCols<3>() * bind[v] + m.col(3) +
               offset * deformed_normal(normals, procedural_normals_[i]);
      return;
    }
    const Mat34 m = LinearBlendSkinning::blended_matrix(influences, skinning);
    const Vec3 lbs = m.leftCols<3>() * bind[v] + m.col(3);
    out[v] = no_push && !negative_zero(lbs)
                 ? lbs
                 : Vec3(lbs + offset * deformed_normal(normal_matrix(m), procedural_normals_[i]));
  };
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, procedural_runs_.size(), 1),
                    [&](const auto& r) {
                      for (std::size_t k = r.begin(); k != r.end(); ++k) {
                        const LbsRun& run = procedural_runs_[k];
                        if (!no_push || run.bone == kBlendedRun) {
                          for (std::size_t i = run.first; i != run.last; ++i) place(i);
                          continue;
                        }
                        // As LBS, then again with the (zero) push where it may differ.
                        const std::uint32_t v0 = procedural_vertices_[run.first];
                        const auto v1 = static_cast<std::uint32_t>(v0 + (run.last - run.first));
                        detail::rigid_lbs(skinning[run.bone], bind, out.data(), v0, v1);
                        for (std::uint32_t v = v0; v != v1; ++v)
                          if (negative_zero(out[v])) place(run.first + (v - v0));
                      }
                    });
}

void ControlClusterMethod::deform_frame(const FrameInputs& frame, std::span<Vec3> out) const {
  const std::size_t n = out.size();
  const std::span<const Mat34> skinning = frame.skinning;
  const Vec3* bind = rig_.bind_mesh.positions.data();
  const SkinWeights& weights = rig_.weights;
  const auto lbs_matrix = [&](std::uint32_t v) {
    return LinearBlendSkinning::blended_matrix(weights.of(v), skinning);
  };

  // Pass 1: cluster vertices, each by its group's deformer.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lbs_runs_.size(), 1), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const LbsRun& run = lbs_runs_[i];
      if (run.bone == kBlendedRun) {
        for (std::uint32_t v = run.first; v != run.last; ++v)
          out[v] = LinearBlendSkinning::skin_point(weights.of(v), skinning.data(), bind[v]);
        continue;
      }
      detail::rigid_lbs(skinning[run.bone], bind, out.data(), run.first, run.last);
    }
  });
  const auto& sampled = sample_cluster_.vertices();
  const bool collapse_blend = !collapse_at_sample_.empty();
  const bool bone_frame = params_.spline_frame == SplineFrame::kBone;
  const std::vector<DualQuaternion> bone_dqs =
      any_frame_ || collapse_blend || bone_frame
          ? DualQuaternionSkinning::bone_dual_quaternions(skinning)
          : std::vector<DualQuaternion>{};
  if (!sampled.empty()) {
    const std::vector<double> blend = sample_cluster_.blend_weights(frame.pose);
    const auto place_sample = [&](std::size_t i) {
      const std::uint32_t v = sampled[i];
      const Mat34 m = lbs_matrix(v);
      if (!collapse_blend || !(collapse_at_sample_[i] > 0.0)) {
        out[v] = m.leftCols<3>() * (bind[v] + sample_cluster_.displacement(i, blend)) + m.col(3);
        return;
      }
      const auto influences = weights.of(v);
      const double scale =
          std::min(1.0, blend_collapse(influences, skinning) / collapse_at_sample_[i]);
      if (bone_frame) {
        // The correction over the bones' frame, in rest space (bind_collapse_blend).
        out[v] = DualQuaternionSkinning::skin_point(influences, bone_dqs.data(),
                                                    bind[v] + scale * collapse_offsets_[i]);
        return;
      }
      out[v] = m.leftCols<3>() * bind[v] + m.col(3);
      if (scale > 0.0)
        out[v] += scale * blended_rotation(influences, bone_dqs).rotate(collapse_offsets_[i]);
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sampled.size(), kVertexGrain),
                      [&](const auto& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) place_sample(i);
                      });
  }
  if (!procedural_vertices_.empty()) place_procedural(skinning, out);

  // Pass 2: the chain segments through the deformed knots, chain by chain (t recomputed);
  // under SplineFrame::kBone through the knots taken back to rest space by their own DQS.
  // Pass 3: the free vertices, averaged over their chains. Both run twice: for the chains
  // whose knots are all cluster vertices, then for those whose end knots the first pass 3
  // has just placed (the chains round a sample ring).
  std::unique_lock<std::mutex> buffer_lock(segment_buffer_mutex_, std::try_to_lock);
  std::vector<double> own_segments;
  std::vector<Vec3> own_rest;
  std::vector<double>& segment_data = buffer_lock.owns_lock() ? segment_buffer_ : own_segments;
  segment_data.resize(12 * read_segment_count_);  // every element is rewritten below
  const SegmentColumns segments{segment_data.data(), read_segment_count_};
  Vec3* rest = nullptr;
  // A vertex with one influence moves rigidly with its bone: its frame as a matrix, formed
  // once per bone, costs 9 multiply-adds instead of a blend and a normalisation (DQS's own
  // shortcut, so the result is DQS's). Between the knot rings that is most free vertices.
  std::vector<Mat34> rigid;
  if (bone_frame) {
    for (const DualQuaternion& b : bone_dqs) rigid.push_back(b.to_matrix());
    std::vector<Vec3>& buffer = buffer_lock.owns_lock() ? rest_buffer_ : own_rest;
    buffer.resize(n);  // only the knots' entries are read, each after it is written
    rest = buffer.data();
    // The inverse of each bone's rigid frame, for the knots with one influence.
    std::vector<Mat34> inverse(bone_dqs.size());
    for (std::size_t b = 0; b < bone_dqs.size(); ++b) {
      const Mat34& m = rigid[b];
      inverse[b].leftCols<3>() = m.leftCols<3>().transpose();
      inverse[b].col(3) = -(m.leftCols<3>().transpose() * m.col(3));
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rest_knots_.size(), kVertexGrain),
                      [&](const auto& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) {
                          const std::uint32_t v = rest_knots_[i];
                          const auto influences = weights.of(v);
                          if (influences.size() == 1) {
                            const Mat34& m = inverse[influences[0].bone];
                            rest[v] = m.leftCols<3>() * out[v] + m.col(3);
                          } else {
                            rest[v] = blended_frame(influences, bone_dqs).unapply(out[v]);
                          }
                        }
                      });
  }
  const std::span<const Vec3> knots =
      bone_frame ? std::span<const Vec3>(rest, n) : std::span<const Vec3>(out.data(), n);
  const auto build = [&](const std::vector<SegmentJob>& jobs) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, jobs.size(), 256), [&](const auto& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k)
        segments.store(jobs[k].slot, job_segment(jobs[k], knots));
    });
  };
  std::vector<DualQuaternionSkinning::Frame> shared(shared_frame_rows_.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, shared.size(), 256), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k)
      shared[k] =
          DualQuaternionSkinning::blended_frame(weights.of(shared_frame_rows_[k]), bone_dqs.data());
  });
  build(level0_segments_);
  place_free_vertices(0, level1_run_begin_, segments, bone_dqs, rigid, shared, out);
  if (!level1_segments_.empty()) {
    // The level-1 chains' derived knots, in rest space under SplineFrame::kBone.
    for (const std::uint32_t i : derived_knots_) rest[free_vertices_[i]] = rest_point(i, segments);
    build(level1_segments_);
    place_free_vertices(level1_run_begin_, free_runs_.size(), segments, bone_dqs, rigid, shared,
                        out);
  }
}

}  // namespace ccm
