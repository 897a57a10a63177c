// ControlClusterMethod's bind-time work: the free vertices' places on their chains, the
// shared limb frames, and the sample cluster's correction at its pose.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <ccm/deform/blend_collapse.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <limits>
#include <string>
#include <unordered_map>

#include "ccm_frames.hpp"

namespace ccm {

using detail::blended_frame;
using detail::blended_rotation;

void ControlClusterMethod::bind_free_vertices() {
  const Rig& rig = rig_;
  const CcmLayout& layout = layout_;
  const std::vector<Vec3>& bind = rig.bind_mesh.positions;
  const std::size_t n = bind.size();
  const double tiny = 1e-12 * rig.limb_radius;

  // A chain's knots: its cluster vertices, and for a level-1 chain its derived end knots.
  const auto is_knot = [&](const SplineChain& chain, std::size_t i) {
    const std::size_t ends = chain.derived_end_knots;
    return layout.kind[chain.vertices[i]] != ClusterKind::kFree || i < ends ||
           i + ends >= chain.vertices.size();
  };
  // Free vertices bound inside level-1 chains: a level-1 chain may not end on one of them,
  // since its derived knots must be placed before it is built.
  std::vector<bool> inside_level1(n, false);
  for (const SplineChain& chain : layout.chains) {
    if (chain.derived_end_knots == 0) continue;
    for (std::size_t i = 0; i < chain.vertices.size(); ++i)
      if (!is_knot(chain, i)) inside_level1[chain.vertices[i]] = true;
  }

  // A free vertex's binding as found: segment (chain numbering until slots are assigned),
  // parameter and offset.
  struct FoundBinding {
    std::uint32_t segment = 0;
    double u = 0.0;
    Vec3 offset = Vec3::Zero();
  };
  std::vector<std::pair<std::uint32_t, FoundBinding>> pairs;
  std::vector<std::uint32_t> level1_spline_chains;
  std::vector<bool> on_chain(n, false), on_level1(n, false);
  std::vector<Vec3> bind_knots;
  for (std::size_t c = 0; c < layout.chains.size(); ++c) {
    const SplineChain& spline_chain = layout.chains[c];
    const std::vector<std::uint32_t>& chain = spline_chain.vertices;
    const bool level1 = spline_chain.derived_end_knots > 0;
    if (level1) {
      bool ends_ok = chain.size() > 2 * std::size_t{spline_chain.derived_end_knots};
      for (std::size_t i = 0; ends_ok && i < chain.size(); ++i)
        if (layout.kind[chain[i]] == ClusterKind::kFree && is_knot(spline_chain, i) &&
            inside_level1[chain[i]])
          ends_ok = false;
      if (!ends_ok) {
        warnings_.add("ccm_chain_ends_on_derived_vertex",
                      fmt::format("chain {}: a derived end knot is itself placed by a chain "
                                  "with derived ends, or the chain is too short; chain skipped",
                                  c));
        continue;
      }
    }
    std::vector<std::size_t> knot_at;  // positions in the chain of its knots
    for (std::size_t i = 0; i < chain.size(); ++i)
      if (is_knot(spline_chain, i)) knot_at.push_back(i);

    // The chain's bind segments, built by the same code as every frame's.
    const std::size_t first_segment = segment_count_;
    std::vector<HermiteSegment> bind_segments;
    if (knot_at.size() >= 2) {
      for (const std::size_t i : knot_at) chain_knots_.push_back(chain[i]);
      chain_knot_offsets_.push_back(static_cast<std::uint32_t>(chain_knots_.size()));
      const auto spline_index = static_cast<std::uint32_t>(chain_knot_offsets_.size() - 2);
      if (level1) level1_spline_chains.push_back(spline_index);
      bind_knots.clear();
      for (const std::size_t i : knot_at) bind_knots.push_back(bind[chain[i]]);
      for (std::size_t k = 0; k + 1 < bind_knots.size(); ++k)
        bind_segments.push_back(
            chain_segment(bind_knots, k, params_.alpha, params_.tension, params_.tangent_rule));
      segment_count_ += bind_segments.size();
      for (std::size_t k = 0; k + 1 < knot_at.size(); ++k) {
        const std::uint32_t a = chain[knot_at[k]], b = chain[knot_at[k + 1]];
        if ((bind[a] - bind[b]).norm() <= tiny)
          warnings_.add(
              "ccm_coincident_knots",
              fmt::format("chain {}: knots {} and {} coincide in the bind pose", c, a, b));
      }
    }

    std::size_t s = 0;  // the segment whose end knot is the next knot ahead
    for (std::size_t i = 0; i < chain.size(); ++i) {
      const std::uint32_t v = chain[i];
      if (is_knot(spline_chain, i)) continue;
      on_chain[v] = true;
      while (s < knot_at.size() && knot_at[s] < i) ++s;
      // Knot s is the first one after i; a free vertex needs one before it too.
      if (s == 0 || s >= knot_at.size()) {
        warnings_.add("ccm_free_vertex_without_knot",
                      fmt::format("chain {}: free vertex {} has no knot on one side", c, v));
        continue;
      }
      const HermiteSegment& segment = bind_segments[s - 1];
      FoundBinding b;
      b.segment = static_cast<std::uint32_t>(first_segment + s - 1);
      b.u = nearest_parameter(segment, bind[v]);
      b.offset = bind[v] - segment.position(HermiteBasis::at(b.u));
      // Exactly zero below round-off, so vertices on their chain skip the frame rotation.
      if (b.offset.norm() <= tiny) b.offset.setZero();
      if (level1) on_level1[v] = true;
      pairs.emplace_back(v, b);
    }
  }

  // Level-0 free vertices first, then those a level-1 chain also places; by vertex within.
  std::stable_sort(pairs.begin(), pairs.end(), [&](const auto& a, const auto& b) {
    const bool la = on_level1[a.first], lb = on_level1[b.first];
    return la != lb ? lb : a.first < b.first;
  });
  // SplineFrame::kBone: a free vertex with one influence whose segments' knots (with the
  // outer ones their tangents read) are all LBS vertices with one influence lies, in rest
  // space, on its bind spline, since each such knot is at its bind position there. It then
  // lands where its bone's rigid motion puts its bind position, which the LBS pass gives it
  // without the spline. Between the knot rings of a limb that is most free vertices.
  std::vector<bool> rigid_free(n, false);
  if (params_.spline_frame == SplineFrame::kBone) {
    const auto rigid_knot = [&](std::uint32_t v) {
      return layout.kind[v] == ClusterKind::kLbs && rig.weights.of(v).size() == 1;
    };
    std::vector<bool> rigid_segment(segment_count_, false);
    for (std::size_t c = 0; c + 1 < chain_knot_offsets_.size(); ++c) {
      const std::uint32_t first = chain_knot_offsets_[c];
      const std::uint32_t m = chain_knot_offsets_[c + 1] - first;
      for (std::uint32_t k = 0; k + 1 < m; ++k) {
        bool rigid = true;
        for (std::uint32_t j = k == 0 ? 0 : k - 1; j <= std::min(k + 2, m - 1); ++j)
          rigid = rigid && rigid_knot(chain_knots_[first + j]);
        rigid_segment[first - c + k] = rigid;
      }
    }
    for (const auto& [v, b] : pairs) rigid_free[v] = rig.weights.of(v).size() == 1;
    for (const auto& [v, b] : pairs)
      if (!rigid_segment[b.segment]) rigid_free[v] = false;
  }
  std::vector<bool> bound(n, false);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::uint32_t v = pairs[i].first;
    if (rigid_free[v]) {
      if (i == 0 || pairs[i - 1].first != v) lbs_vertices_.push_back(v);
      continue;
    }
    if (i == 0 || pairs[i - 1].first != v) {
      free_vertices_.push_back(v);
      binding_offsets_.push_back(static_cast<std::uint32_t>(bindings_.size()));
      needs_frame_.push_back(0);
      bound[v] = true;
      if (!on_level1[v]) level1_begin_ = free_vertices_.size();
    }
    const FoundBinding& found = pairs[i].second;
    FreeBinding b;
    b.segment = found.segment;
    b.u = found.u;
    if (!found.offset.isZero(0.0)) {
      needs_frame_.back() = 1;
      b.offset = static_cast<std::uint32_t>(detail_offsets_.size());
      detail_offsets_.push_back(found.offset);
    }
    bindings_.push_back(b);
  }
  binding_offsets_.push_back(static_cast<std::uint32_t>(bindings_.size()));
  // Frame-buffer slots in the order the free-vertex pass reads the segments; segments no
  // free vertex reads go last.
  constexpr std::uint32_t kUnassigned = std::numeric_limits<std::uint32_t>::max();
  segment_slot_.assign(segment_count_, kUnassigned);
  std::uint32_t next_slot = 0;
  for (FreeBinding& b : bindings_) {
    if (segment_slot_[b.segment] == kUnassigned) segment_slot_[b.segment] = next_slot++;
    b.segment = segment_slot_[b.segment];
  }
  read_segment_count_ = next_slot;
  for (std::uint32_t& slot : segment_slot_)
    if (slot == kUnassigned) slot = next_slot++;
  // The segments a frame builds: those read, each with the knots it needs.
  std::vector<bool> level1_chain(chain_knot_offsets_.size() - 1, false);
  for (const std::uint32_t c : level1_spline_chains) level1_chain[c] = true;
  for (std::uint32_t c = 0; c + 1 < chain_knot_offsets_.size(); ++c) {
    const std::uint32_t first = chain_knot_offsets_[c];
    const std::uint32_t m = chain_knot_offsets_[c + 1] - first;
    for (std::uint32_t k = 0; k + 1 < m; ++k) {
      const std::uint32_t slot = segment_slot_[first - c + k];
      if (slot >= read_segment_count_) continue;
      SegmentJob job;
      job.slot = slot;
      job.phantom_before = k == 0;
      job.phantom_after = k + 2 == m;
      job.knots = {chain_knots_[first + (job.phantom_before ? k : k - 1)], chain_knots_[first + k],
                   chain_knots_[first + k + 1],
                   chain_knots_[first + (job.phantom_after ? k + 1 : k + 2)]};
      (level1_chain[c] ? level1_segments_ : level0_segments_).push_back(job);
    }
  }
  for (std::vector<SegmentJob>* jobs : {&level0_segments_, &level1_segments_})
    std::sort(jobs->begin(), jobs->end(),
              [](const SegmentJob& a, const SegmentJob& b) { return a.slot < b.slot; });
  // Once here, not a scan of every free vertex each frame.
  any_frame_ = std::find(needs_frame_.begin(), needs_frame_.end(), 1) != needs_frame_.end();

  for (std::size_t v = 0; v < n; ++v) {
    if (layout.kind[v] != ClusterKind::kFree || bound[v] || rigid_free[v]) continue;
    warnings_.add(
        "ccm_free_vertex_lbs_fallback",
        fmt::format("free vertex {} is {}; it uses LBS", v,
                    on_chain[v] ? "on no chain segment with knots on both sides" : "on no chain"));
    lbs_vertices_.push_back(static_cast<std::uint32_t>(v));
  }

  // SplineFrame::kBone: the knots the free-vertex pass does not place are taken back to rest
  // space each frame (the others it leaves there itself).
  if (params_.spline_frame == SplineFrame::kBone) {
    bind_shared_frames();
    rest_knots_.clear();
    for (const std::vector<SegmentJob>* jobs : {&level0_segments_, &level1_segments_})
      for (const SegmentJob& job : *jobs)
        rest_knots_.insert(rest_knots_.end(), job.knots.begin(), job.knots.end());
    std::sort(rest_knots_.begin(), rest_knots_.end());
    rest_knots_.erase(std::unique(rest_knots_.begin(), rest_knots_.end()), rest_knots_.end());
    rest_knots_.erase(std::remove_if(rest_knots_.begin(), rest_knots_.end(),
                                     [&](std::uint32_t v) { return bound[v]; }),
                      rest_knots_.end());
  }
  bind_free_runs();
}

void ControlClusterMethod::bind_free_runs() {
  const bool bone_frame = params_.spline_frame == SplineFrame::kBone;
  // The transform a run would place free vertex i by, or kGeneralRun.
  const auto frame_of = [&](std::size_t i) -> std::uint32_t {
    if (!bone_frame || binding_offsets_[i + 1] - binding_offsets_[i] != 1 ||
        bindings_[binding_offsets_[i]].offset != kNoOffset)
      return kGeneralRun;
    const auto influences = rig_.weights.of(free_vertices_[i]);
    if (influences.size() == 1)
      return influences[0].bone < kRigidRun ? kRigidRun | influences[0].bone : kGeneralRun;
    return shared_frame_of_.empty() || shared_frame_of_[i] >= kRigidRun ? kGeneralRun
                                                                        : shared_frame_of_[i];
  };
  const auto add_runs = [&](std::size_t begin, std::size_t end) {
    const std::size_t level_start = free_runs_.size();
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t frame = frame_of(i);
      bool extend = free_runs_.size() > level_start;
      if (extend) {
        const FreeRun& run = free_runs_.back();
        extend = run.frame == frame && run.last - run.first < kVertexGrain;
        if (extend && frame != kGeneralRun)
          extend = free_vertices_[i] == free_vertices_[i - 1] + 1 &&
                   bindings_[binding_offsets_[i]].segment ==
                       bindings_[binding_offsets_[i - 1]].segment + 1;
      }
      if (!extend) {
        const auto first = static_cast<std::uint32_t>(i);
        free_runs_.push_back({first, first, frame});
      }
      ++free_runs_.back().last;
    }
  };
  add_runs(0, level1_begin_);
  level1_run_begin_ = free_runs_.size();
  add_runs(level1_begin_, free_vertices_.size());

  if (!bone_frame) return;
  std::vector<bool> derived(rig_.bind_mesh.vertex_count(), false);
  for (const SegmentJob& job : level1_segments_)
    for (const std::uint32_t k : job.knots) derived[k] = true;
  for (std::size_t i = 0; i < level1_begin_; ++i)
    if (derived[free_vertices_[i]]) derived_knots_.push_back(static_cast<std::uint32_t>(i));
}

void ControlClusterMethod::bind_shared_frames() {
  const SkinWeights& weights = rig_.weights;
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> frame_of(free_vertices_.size(), kNone);
  std::unordered_map<std::string, std::uint32_t> row_frame;
  std::size_t blended = 0;
  std::string key;
  for (std::size_t i = 0; i < free_vertices_.size(); ++i) {
    const auto influences = weights.of(free_vertices_[i]);
    if (influences.size() < 2) continue;
    ++blended;
    key.clear();
    for (const Influence& inf : influences) {
      const std::uint64_t bits = std::bit_cast<std::uint64_t>(inf.weight);
      key.append(reinterpret_cast<const char*>(&inf.bone), sizeof(inf.bone));
      key.append(reinterpret_cast<const char*>(&bits), sizeof(bits));
    }
    const auto [it, added] =
        row_frame.emplace(key, static_cast<std::uint32_t>(shared_frame_rows_.size()));
    if (added) shared_frame_rows_.push_back(free_vertices_[i]);
    frame_of[i] = it->second;
  }
  if (shared_frame_rows_.empty() || 4 * shared_frame_rows_.size() > blended) {
    shared_frame_rows_.clear();
    return;
  }
  shared_frame_of_ = std::move(frame_of);
}

void ControlClusterMethod::bind_collapse_blend(const ShapeSample& sample) {
  const std::vector<Mat34> skinning = rig_.skeleton.skinning_matrices(sample.pose);
  const std::vector<DualQuaternion> bone_dqs =
      DualQuaternionSkinning::bone_dual_quaternions(skinning);
  const auto& sampled = sample_cluster_.vertices();
  collapse_offsets_.assign(sampled.size(), Vec3::Zero());
  collapse_at_sample_.assign(sampled.size(), 0.0);
  std::size_t uncollapsed = 0;
  for (std::size_t i = 0; i < sampled.size(); ++i) {
    const std::uint32_t v = sampled[i];
    const auto influences = rig_.weights.of(v);
    const double collapse = blend_collapse(influences, skinning);
    // Below this LBS keeps the vertex where it was (a rigidly bound sculpted vertex): its
    // correction is not explained by the collapse and would be scaled by noise.
    if (!(collapse > 1e-6)) {
      ++uncollapsed;
      continue;
    }
    const Vec3& bind = rig_.bind_mesh.positions[v];
    if (params_.spline_frame == SplineFrame::kBone) {
      // In the bones' frame the correction is what the sculpt adds to that frame's own shape
      // (DQS's), so the sample cluster and the chains through it agree on what is corrected.
      collapse_offsets_[i] =
          blended_frame(influences, bone_dqs).unapply(sample.positions[v]) - bind;
    } else {
      const Vec3 lbs = LinearBlendSkinning::skin_point(influences, skinning.data(), bind);
      collapse_offsets_[i] =
          blended_rotation(influences, bone_dqs).unrotate(sample.positions[v] - lbs);
    }
    collapse_at_sample_[i] = collapse;
  }
  if (uncollapsed > 0)
    warnings_.add("ccm_sample_vertex_not_collapsed",
                  fmt::format("rig '{}': {} sample-cluster vertices are not collapsed by LBS at "
                              "the sample pose; they use the pose-space RBF",
                              rig_.name, uncollapsed));
}

}  // namespace ccm
