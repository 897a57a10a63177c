// ControlClusterMethod's frame: the cluster vertices by their groups' deformers, the chain
// segments through the knots, then the free vertices on them.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <ccm/kernel/blend_collapse.hpp>
#include <ccm/kernel/ccm.hpp>
#include <ccm/kernel/dqs.hpp>
#include <ccm/kernel/errors.hpp>
#include <ccm/kernel/lbs.hpp>
#include <ccm/kernel/vertex_normals.hpp>

#include "ccm_frames.hpp"

namespace ccm {

using detail::blended_frame;
using detail::blended_rotation;
using detail::RigidFrame;
constexpr std::size_t kGrain = detail::kCcmGrain;

HermiteSegment ControlClusterMethod::job_segment(const SegmentJob& job,
                                                 std::span<const Vec3> positions) const {
  return cardinal_segment(segment_knots(job.phantom_before ? nullptr : &positions[job.knots[0]],
                                        positions[job.knots[1]], positions[job.knots[2]],
                                        job.phantom_after ? nullptr : &positions[job.knots[3]]),
                          params_.alpha, params_.tension, params_.tangent_rule);
}

void ControlClusterMethod::place_free_vertices(
    std::size_t first_vertex, std::size_t last_vertex, std::span<const HermiteSegment> segments,
    std::span<const DualQuaternion> bone_dqs, std::span<const DualQuaternionSkinning::Frame> shared,
    std::span<Vec3> out, Vec3* rest) const {
  const SkinWeights& weights = rig_.weights;
  const bool bone_frame = params_.spline_frame == SplineFrame::kBone;
  // A vertex with one influence moves rigidly with its bone: its frame as a matrix, formed
  // once per bone, costs 9 multiply-adds instead of a blend and a normalisation (DQS's own
  // shortcut, so the result is DQS's). Between the knot rings that is most free vertices.
  std::vector<Mat34> rigid;
  if (bone_frame)
    for (const DualQuaternion& b : bone_dqs) rigid.push_back(b.to_matrix());
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(first_vertex, last_vertex, kGrain), [&](const auto& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const std::uint32_t v = free_vertices_[i];
          const std::uint32_t first = binding_offsets_[i], last = binding_offsets_[i + 1];
          Vec3 sum = Vec3::Zero();
          if (bone_frame) {
            // In rest space the offsets are already in the bind frame.
            for (std::uint32_t b = first; b != last; ++b) {
              const FreeBinding& fb = bindings_[b];
              const Vec3 on_chain = segments[fb.segment].position(HermiteBasis::at(fb.u));
              if (fb.offset == kNoOffset)
                sum += on_chain;
              else
                sum += on_chain + detail_offsets_[fb.offset];
            }
            const Vec3 at_rest = last - first == 1 ? sum : Vec3(sum / double(last - first));
            if (rest) rest[v] = at_rest;  // a derived knot of a level-1 chain
            const auto influences = weights.of(v);
            if (influences.size() == 1) {
              const Mat34& m = rigid[influences[0].bone];
              out[v] = m.leftCols<3>() * at_rest + m.col(3);
            } else {
              out[v] = shared_frame_of_.empty() ? DualQuaternionSkinning::skin_point(
                                                      influences, bone_dqs.data(), at_rest)
                                                : shared[shared_frame_of_[i]].apply(at_rest);
            }
            continue;
          }
          RigidFrame frame;
          if (needs_frame_[i]) frame = blended_rotation(weights.of(v), bone_dqs);
          for (std::uint32_t b = first; b != last; ++b) {
            const FreeBinding& fb = bindings_[b];
            sum += segments[fb.segment].position(HermiteBasis::at(fb.u));
            if (fb.offset != kNoOffset) sum += frame.rotate(detail_offsets_[fb.offset]);
          }
          out[v] = last - first == 1 ? sum : Vec3(sum / double(last - first));
        }
      });
}

void ControlClusterMethod::deform(const Pose& pose, std::span<Vec3> out) const {
  const std::size_t n = rig_.bind_mesh.vertex_count();
  if (out.size() != n)
    throw InputError(fmt::format("ccm: output has {} positions, mesh has {}", out.size(), n));
  const std::vector<Mat34> skinning = rig_.skeleton.skinning_matrices(pose);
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
      // skin_point's expression for one influence of weight 1.
      const Mat34& m = skinning[run.bone];
      for (std::uint32_t v = run.first; v != run.last; ++v)
        out[v] = m.leftCols<3>() * bind[v] + m.col(3);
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
    const std::vector<double> blend = sample_cluster_.blend_weights(pose);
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
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sampled.size(), kGrain),
                      [&](const auto& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i) place_sample(i);
                      });
  }
  if (!procedural_vertices_.empty()) {
    const double push = bulge_.push(joint_bend_angle(rig_.joints[bulge_joint_], skinning));
    // A vertex on one bone with weight 1 has that bone's matrix (1 * S is S to the bit), so
    // its normals' cofactor matrix is formed once per bone, not per vertex.
    std::vector<Eigen::Matrix3d> bone_normal_matrix;
    for (const Mat34& s : skinning) bone_normal_matrix.push_back(normal_matrix(s));
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, procedural_vertices_.size(), kGrain),
        [&](const auto& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const std::uint32_t v = procedural_vertices_[i];
            const auto influences = weights.of(v);
            const double offset = push * procedural_weights_[i];
            if (influences.size() == 1 && influences[0].weight == 1.0) {
              const Mat34& m = skinning[influences[0].bone];
              out[v] = m.leftCols<3>() * bind[v] + m.col(3) +
                       offset * deformed_normal(bone_normal_matrix[influences[0].bone],
                                                procedural_normals_[i]);
              continue;
            }
            const Mat34 m = lbs_matrix(v);
            out[v] = m.leftCols<3>() * bind[v] + m.col(3) +
                     offset * deformed_normal(normal_matrix(m), procedural_normals_[i]);
          }
        });
  }

  // Pass 2: the chain segments through the deformed knots, chain by chain (t recomputed);
  // under SplineFrame::kBone through the knots taken back to rest space by their own DQS.
  // Pass 3: the free vertices, averaged over their chains. Both run twice: for the chains
  // whose knots are all cluster vertices, then for those whose end knots the first pass 3
  // has just placed (the chains round a sample ring).
  std::unique_lock<std::mutex> buffer_lock(segment_buffer_mutex_, std::try_to_lock);
  std::vector<HermiteSegment> own_segments;
  std::vector<Vec3> own_rest;
  std::vector<HermiteSegment>& segments = buffer_lock.owns_lock() ? segment_buffer_ : own_segments;
  segments.resize(read_segment_count_);  // every element is rewritten below
  Vec3* rest = nullptr;
  if (bone_frame) {
    std::vector<Vec3>& buffer = buffer_lock.owns_lock() ? rest_buffer_ : own_rest;
    buffer.resize(n);  // only the knots' entries are read, each after it is written
    rest = buffer.data();
    // The inverse of each bone's rigid frame, for the knots with one influence (see
    // place_free_vertices).
    std::vector<Mat34> inverse(bone_dqs.size());
    for (std::size_t b = 0; b < bone_dqs.size(); ++b) {
      const Mat34 m = bone_dqs[b].to_matrix();
      inverse[b].leftCols<3>() = m.leftCols<3>().transpose();
      inverse[b].col(3) = -(m.leftCols<3>().transpose() * m.col(3));
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rest_knots_.size(), kGrain),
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
        segments[jobs[k].slot] = job_segment(jobs[k], knots);
    });
  };
  std::vector<DualQuaternionSkinning::Frame> shared(shared_frame_rows_.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, shared.size(), 256), [&](const auto& r) {
    for (std::size_t k = r.begin(); k != r.end(); ++k)
      shared[k] =
          DualQuaternionSkinning::blended_frame(weights.of(shared_frame_rows_[k]), bone_dqs.data());
  });
  build(level0_segments_);
  place_free_vertices(0, level1_begin_, segments, bone_dqs, shared, out,
                      level1_segments_.empty() ? nullptr : rest);
  if (!level1_segments_.empty()) {
    build(level1_segments_);
    place_free_vertices(level1_begin_, free_vertices_.size(), segments, bone_dqs, shared, out,
                        nullptr);
  }
}

}  // namespace ccm
