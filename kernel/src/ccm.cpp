#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <ccm/kernel/blend_collapse.hpp>
#include <ccm/kernel/ccm.hpp>
#include <ccm/kernel/dqs.hpp>
#include <ccm/kernel/errors.hpp>
#include <ccm/kernel/knot_parameterization.hpp>
#include <ccm/kernel/lbs.hpp>
#include <ccm/kernel/vertex_normals.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>

namespace ccm {
namespace {

constexpr std::size_t kGrain = 2048;

const Rig& checked_rig(const Rig& rig, const CcmLayout& layout) {
  validate_rig(rig);
  if (layout.kind.size() != rig.bind_mesh.vertex_count())
    throw InputError(
        fmt::format("ccm: rig '{}' has no CCM layout ({} vertex kinds for {} vertices)", rig.name,
                    layout.kind.size(), rig.bind_mesh.vertex_count()));
  for (const SplineChain& chain : layout.chains)
    for (const std::uint32_t v : chain.vertices)
      if (v >= layout.kind.size())
        throw InputError(fmt::format("ccm: rig '{}': a chain lists vertex {} of {}", rig.name, v,
                                     layout.kind.size()));
  return rig;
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

// A vertex's blended DQS transform (the kernel's one blend, DualQuaternionBlend): CCM's limb
// frame, so a free vertex whose chain passes through its bind position lands exactly where
// DQS puts it.
using RigidFrame = DualQuaternionSkinning::Frame;
inline RigidFrame blended_frame(std::span<const Influence> influences,
                                std::span<const DualQuaternion> bones) {
  return DualQuaternionSkinning::blended_frame(influences, bones.data());
}

// The rotation of the same blend, for SplineFrame::kWorld's offsets (no translation), rounded
// as those were recorded (DualQuaternionBlend::normalise_rotation_by_division). One
// influence: the bone's own rotation, as it is.
inline RigidFrame blended_rotation(std::span<const Influence> influences,
                                   std::span<const DualQuaternion> bones) {
  RigidFrame f;
  if (influences.size() == 1) {
    const Eigen::Vector4d& q = bones[influences[0].bone].real;
    f.r0 = q[0], f.r1 = q[1], f.r2 = q[2], f.r3 = q[3];
    return f;
  }
  DualQuaternionBlend b = DualQuaternionSkinning::aligned_sum(influences, bones.data());
  b.normalise_rotation_by_division();
  f.r0 = b.r0, f.r1 = b.r1, f.r2 = b.r2, f.r3 = b.r3;
  return f;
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
    : rig_(checked_rig(rig, layout_in)),
      layout_(std::move(layout_in)),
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
      for (const std::uint32_t v : procedural) {
        procedural_normals_.push_back(normals[v]);
        procedural_weights_.push_back(layout.procedural_weight.empty()
                                          ? 1.0
                                          : std::clamp(layout.procedural_weight[v], 0.0, 1.0));
      }
    }
  }

  const std::vector<std::uint32_t> lbs = vertices_of_kind(layout, ClusterKind::kLbs);
  lbs_vertices_.insert(lbs_vertices_.end(), lbs.begin(), lbs.end());
  bind_free_vertices();
  std::sort(lbs_vertices_.begin(), lbs_vertices_.end());
  for (const std::uint32_t v : lbs_vertices_) {
    if (!lbs_runs_.empty() && lbs_runs_.back().second > v) continue;  // listed twice
    if (lbs_runs_.empty() || lbs_runs_.back().second != v ||
        lbs_runs_.back().second - lbs_runs_.back().first >= kGrain)
      lbs_runs_.emplace_back(v, v);
    ++lbs_runs_.back().second;
  }
}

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
}

HermiteSegment ControlClusterMethod::job_segment(const SegmentJob& job,
                                                 std::span<const Vec3> positions) const {
  return cardinal_segment(segment_knots(job.phantom_before ? nullptr : &positions[job.knots[0]],
                                        positions[job.knots[1]], positions[job.knots[2]],
                                        job.phantom_after ? nullptr : &positions[job.knots[3]]),
                          params_.alpha, params_.tension, params_.tangent_rule);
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
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      for (std::uint32_t v = lbs_runs_[i].first; v != lbs_runs_[i].second; ++v)
        out[v] = LinearBlendSkinning::skin_point(weights.of(v), skinning.data(), bind[v]);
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

double ControlClusterMethod::bytes_per_vertex() const {
  const SkinWeights& w = rig_.weights;
  double total = static_cast<double>(rig_.bind_mesh.vertex_count() * sizeof(Vec3));  // output
  const auto cluster = [&](std::uint32_t v) {
    return sizeof(std::uint32_t) + sizeof(Vec3) + influence_row_bytes(w, v);
  };
  // Pass 1 reads runs, not an index per vertex.
  for (const std::uint32_t v : lbs_vertices_) total += sizeof(Vec3) + influence_row_bytes(w, v);
  total += static_cast<double>(lbs_runs_.size() * 2 * sizeof(std::uint32_t));
  for (const std::uint32_t v : sample_cluster_.vertices())
    total += cluster(v) + sample_cluster_.bytes_per_displaced_vertex();
  total += static_cast<double>(collapse_at_sample_.size() * (sizeof(Vec3) + sizeof(double)));
  for (const std::uint32_t v : procedural_vertices_)
    total += cluster(v) + sizeof(Vec3) + sizeof(double);
  // Each segment a frame builds reads its job and its four knots; its Hermite form is
  // written once and read by its free vertices (counted once: it stays in cache).
  const std::size_t jobs = level0_segments_.size() + level1_segments_.size();
  total += static_cast<double>(
      jobs * (sizeof(SegmentJob) + 4 * sizeof(Vec3) + 2 * sizeof(HermiteSegment)));
  for (std::size_t i = 0; i < free_vertices_.size(); ++i) {
    total += 2 * sizeof(std::uint32_t) + sizeof(std::uint8_t);
    total +=
        static_cast<double>((binding_offsets_[i + 1] - binding_offsets_[i]) * sizeof(FreeBinding));
    for (std::uint32_t b = binding_offsets_[i]; b != binding_offsets_[i + 1]; ++b)
      if (bindings_[b].offset != kNoOffset) total += sizeof(Vec3);
    // SplineFrame::kBone places every free vertex by its blended DQS transform.
    if (needs_frame_[i] || params_.spline_frame == SplineFrame::kBone)
      total += influence_row_bytes(w, free_vertices_[i]);
    if (!shared_frame_of_.empty()) total += sizeof(std::uint32_t);
  }
  // kBone: each rest-space knot is read, taken back and written once per frame.
  for (const std::uint32_t v : rest_knots_) total += 2 * sizeof(Vec3) + influence_row_bytes(w, v);
  return total / static_cast<double>(rig_.bind_mesh.vertex_count());
}

}  // namespace ccm
