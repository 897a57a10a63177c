// ControlClusterMethod: checking the inputs, sorting the vertices into their groups and the
// binding's size. The bind-time work on chains and samples is in ccm_bind.cpp, the per-frame
// passes in ccm_deform.cpp.
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/core/vertex_normals.hpp>
#include <ccm/deform/ccm.hpp>
#include <cmath>
#include <string>

#include "ccm_frames.hpp"

namespace ccm {

namespace {

// The rig itself is validated by Deformer's constructor, before this runs.
CcmLayout checked_layout(const Rig& rig, CcmLayout layout) {
  if (layout.kind.size() != rig.bind_mesh.vertex_count())
    throw InputError(
        fmt::format("ccm: rig '{}' has no CCM layout ({} vertex kinds for {} vertices)", rig.name,
                    layout.kind.size(), rig.bind_mesh.vertex_count()));
  for (const SplineChain& chain : layout.chains)
    for (const std::uint32_t v : chain.vertices)
      if (v >= layout.kind.size())
        throw InputError(fmt::format("ccm: rig '{}': a chain lists vertex {} of {}", rig.name, v,
                                     layout.kind.size()));
  return layout;
}

const CcmParams& checked_params(const CcmParams& p) {
  if (!(p.alpha >= 0.0 && p.alpha <= 1.0))
    throw InputError(fmt::format("ccm: alpha {} must be in [0, 1]", p.alpha));
  if (!(p.tension >= -1.0 && p.tension <= 1.0))
    throw InputError(fmt::format("ccm: tension {} must be in [-1, 1]", p.tension));
  if (!std::isfinite(p.bulge_amplitude))
    throw InputError(fmt::format("ccm: bulge_amplitude {} must be finite", p.bulge_amplitude));
  if (!(p.bulge_full_angle_deg > 0.0) || !std::isfinite(p.bulge_full_angle_deg))
    throw InputError(
        fmt::format("ccm: bulge_full_angle_deg {} must be positive", p.bulge_full_angle_deg));
  if (!(p.sample_rbf_width_deg > 0.0) || !std::isfinite(p.sample_rbf_width_deg))
    throw InputError(
        fmt::format("ccm: sample_rbf_width_deg {} must be positive", p.sample_rbf_width_deg));
  return p;
}

std::vector<std::uint32_t> vertices_of_kind(const CcmLayout& layout, ClusterKind k) {
  std::vector<std::uint32_t> out;
  for (std::size_t v = 0; v < layout.kind.size(); ++v)
    if (layout.kind[v] == k) out.push_back(static_cast<std::uint32_t>(v));
  return out;
}

double influence_row_bytes(const SkinWeights& w, std::uint32_t v) {
  return sizeof(std::uint32_t) + static_cast<double>(w.of(v).size() * sizeof(Influence));
}

}  // namespace

const char* to_string(SampleBlend blend) {
  switch (blend) {
    case SampleBlend::kCollapse:
      return "collapse";
    case SampleBlend::kPoseSpaceRbf:
      return "rbf";
  }
  return "collapse";
}

std::optional<SampleBlend> sample_blend_from_string(std::string_view name) {
  if (name == "collapse") return SampleBlend::kCollapse;
  if (name == "rbf") return SampleBlend::kPoseSpaceRbf;
  return std::nullopt;
}

const char* to_string(SplineFrame frame) {
  switch (frame) {
    case SplineFrame::kBone:
      return "bone";
    case SplineFrame::kWorld:
      return "world";
  }
  return "bone";
}

std::optional<SplineFrame> spline_frame_from_string(std::string_view name) {
  if (name == "bone") return SplineFrame::kBone;
  if (name == "world") return SplineFrame::kWorld;
  return std::nullopt;
}

ControlClusterMethod::ControlClusterMethod(const Rig& rig, const CcmParams& params,
                                           std::vector<ShapeSample> cluster_samples)
    : ControlClusterMethod(rig, params, std::move(cluster_samples), rig.layout) {}

ControlClusterMethod::ControlClusterMethod(const Rig& rig, const CcmParams& params,
                                           std::vector<ShapeSample> cluster_samples,
                                           CcmLayout layout_in)
    : Deformer(rig),
      layout_(checked_layout(rig, std::move(layout_in))),
      params_(checked_params(params)) {
  const CcmLayout& layout = layout_;

  // Sample clusters: PSD's sample pairs restricted to their vertices (blended as
  // params_.sample_blend says, below). An undisplaced sample vertex is
  // exactly an LBS vertex (eq. 4 with d = 0).
  const std::vector<std::uint32_t> sample_candidates =
      vertices_of_kind(layout, ClusterKind::kSample);
  sample_cluster_size_ = sample_candidates.size();
  if (!sample_candidates.empty() && cluster_samples.empty())
    warnings_.add("ccm_sample_cluster_without_samples",
                  fmt::format("rig '{}': {} sample-cluster vertices but no sample; they use LBS",
                              rig.name, sample_candidates.size()));
  if (!cluster_samples.empty())
    sample_cluster_ =
        PoseSpaceSamples(rig, sample_candidates, cluster_samples,
                         params_.sample_rbf_width_deg * M_PI / 180.0, "ccm_sample", warnings_);
  {
    const auto& displaced = sample_cluster_.vertices();
    for (const std::uint32_t v : sample_candidates)
      if (!std::binary_search(displaced.begin(), displaced.end(), v)) lbs_vertices_.push_back(v);
  }
  if (params_.sample_blend == SampleBlend::kCollapse && !sample_cluster_.vertices().empty()) {
    if (cluster_samples.size() == 1)
      bind_collapse_blend(cluster_samples.front());
    else
      warnings_.add("ccm_sample_collapse_needs_one_sample",
                    fmt::format("rig '{}': the sample cluster has {} samples; the collapse "
                                "blend takes one, so it uses the pose-space RBF",
                                rig.name, cluster_samples.size()));
  }

  // Procedural cluster: the bulge driven by one joint.
  const std::vector<std::uint32_t> procedural = vertices_of_kind(layout, ClusterKind::kProcedural);
  if (!procedural.empty()) {
    if (layout.procedural_joint < 0) {
      warnings_.add(
          "ccm_procedural_without_joint",
          fmt::format("rig '{}': {} procedural vertices but no driving joint; they use LBS",
                      rig.name, procedural.size()));
      lbs_vertices_.insert(lbs_vertices_.end(), procedural.begin(), procedural.end());
    } else {
      bulge_joint_ = layout.procedural_joint;
      bulge_.amplitude = params_.bulge_amplitude * rig.limb_radius;
      bulge_.full_angle_rad = params_.bulge_full_angle_deg * M_PI / 180.0;
      const std::vector<Vec3> normals = vertex_normals(rig.bind_mesh);
      procedural_vertices_ = procedural;
      procedural_normals_bounded_ = true;
      for (const std::uint32_t v : procedural) {
        procedural_normals_.push_back(normals[v]);
        procedural_weights_.push_back(layout.procedural_weight.empty()
                                          ? 1.0
                                          : std::clamp(layout.procedural_weight[v], 0.0, 1.0));
        procedural_normals_bounded_ = procedural_normals_bounded_ &&
                                      (normals[v].array().abs() <= 2.0).all() &&
                                      !std::isnan(procedural_weights_.back());
      }
    }
  }

  const std::vector<std::uint32_t> lbs = vertices_of_kind(layout, ClusterKind::kLbs);
  lbs_vertices_.insert(lbs_vertices_.end(), lbs.begin(), lbs.end());
  bind_free_vertices();
  std::sort(lbs_vertices_.begin(), lbs_vertices_.end());
  const auto run_bone = [&](std::uint32_t v) {
    const auto influences = rig.weights.of(v);
    return influences.size() == 1 && influences[0].weight == 1.0 ? influences[0].bone : kBlendedRun;
  };
  for (std::size_t i = 0; i < procedural_vertices_.size(); ++i) {
    const std::uint32_t v = procedural_vertices_[i], bone = run_bone(v);
    std::vector<LbsRun>& runs = procedural_runs_;
    if (runs.empty() || procedural_vertices_[i - 1] + 1 != v || runs.back().bone != bone ||
        runs.back().last - runs.back().first >= kVertexGrain)
      runs.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i), bone});
    ++runs.back().last;
  }
  for (const std::uint32_t v : lbs_vertices_) {
    if (!lbs_runs_.empty() && lbs_runs_.back().last > v) continue;  // listed twice
    const std::uint32_t bone = run_bone(v);
    if (lbs_runs_.empty() || lbs_runs_.back().last != v || lbs_runs_.back().bone != bone ||
        lbs_runs_.back().last - lbs_runs_.back().first >= kVertexGrain)
      lbs_runs_.push_back({v, v, bone});
    ++lbs_runs_.back().last;
  }
}

double ControlClusterMethod::bytes_per_vertex() const {
  const SkinWeights& w = rig_.weights;
  double total = static_cast<double>(rig_.bind_mesh.vertex_count() * sizeof(Vec3));  // output
  const auto cluster = [&](std::uint32_t v) {
    return sizeof(std::uint32_t) + sizeof(Vec3) + influence_row_bytes(w, v);
  };
  // Pass 1 reads runs, not an index per vertex, and the weights only in blended runs.
  for (const LbsRun& run : lbs_runs_) {
    total += sizeof(LbsRun);
    for (std::uint32_t v = run.first; v != run.last; ++v)
      total += sizeof(Vec3) + (run.bone == kBlendedRun ? influence_row_bytes(w, v) : 0.0);
  }
  for (const std::uint32_t v : sample_cluster_.vertices())
    total += cluster(v) + sample_cluster_.bytes_per_displaced_vertex();
  total += static_cast<double>(collapse_at_sample_.size() * (sizeof(Vec3) + sizeof(double)));
  // With a zero amplitude the push is zero every frame and a one-bone run reads only the
  // bind positions (place_procedural).
  const bool no_push = bulge_.amplitude == 0.0 && procedural_normals_bounded_;
  for (const LbsRun& run : procedural_runs_) {
    total += sizeof(LbsRun);
    for (std::uint32_t i = run.first; i != run.last; ++i)
      total += no_push && run.bone != kBlendedRun
                   ? sizeof(Vec3)
                   : cluster(procedural_vertices_[i]) + sizeof(Vec3) + sizeof(double);
  }
  // Each segment a frame builds reads its job and its four knots; its 12 coordinates are
  // written once and read by its free vertices (counted once: it stays in cache).
  const std::size_t jobs = level0_segments_.size() + level1_segments_.size();
  total +=
      static_cast<double>(jobs * (sizeof(SegmentJob) + 4 * sizeof(Vec3) + 2 * 12 * sizeof(double)));
  // A run with a frame reads one binding per vertex; the others read per vertex its index,
  // its bindings, and what places it.
  for (const FreeRun& run : free_runs_) {
    total += sizeof(FreeRun);
    if (run.frame != kGeneralRun) {
      total += static_cast<double>((run.last - run.first) * sizeof(FreeBinding));
      continue;
    }
    for (std::size_t i = run.first; i != run.last; ++i) {
      total += 2 * sizeof(std::uint32_t) + sizeof(std::uint8_t);
      total += static_cast<double>((binding_offsets_[i + 1] - binding_offsets_[i]) *
                                   sizeof(FreeBinding));
      for (std::uint32_t b = binding_offsets_[i]; b != binding_offsets_[i + 1]; ++b)
        if (bindings_[b].offset != kNoOffset) total += sizeof(Vec3);
      // SplineFrame::kBone places every free vertex by its blended DQS transform.
      if (needs_frame_[i] || params_.spline_frame == SplineFrame::kBone)
        total += influence_row_bytes(w, free_vertices_[i]);
      if (!shared_frame_of_.empty()) total += sizeof(std::uint32_t);
    }
  }
  // kBone: each rest-space knot is read, taken back and written once per frame.
  for (const std::uint32_t v : rest_knots_) total += 2 * sizeof(Vec3) + influence_row_bytes(w, v);
  return total / static_cast<double>(rig_.bind_mesh.vertex_count());
}

}  // namespace ccm
