#pragma once
// The Control Cluster Method (the paper; DESIGN.md section 3). Cluster vertices are moved by
// their group's deformer (LBS, a PSD-style sample restricted to the group, or the procedural
// bulge); free vertices are placed on cardinal splines through the cluster vertices of their
// chains plus a detail offset, either in the bones' frame (SplineFrame::kBone, the default)
// or in world space with the offset carried by their blended DQS rotation (kWorld).
//
// Binding (once): per chain segment its four knot indices; per free vertex and chain the
// nearest parameter u on the bind spline and the offset v0 - C_bind(u) (kept only where it is
// not zero). A frame: one pass over the cluster vertices, one over the chain segments that
// some free vertex reads and one over the free vertices, the last two once more for the
// chains whose end knots are free vertices (SplineChain::derived_end_knots). Knot parameters
// t are recomputed every frame from the knots (the paper's intent: with chord length the
// parameterisation follows the deformed shape); u stays fixed.
#include <array>
#include <ccm/core/shape_sample.hpp>
#include <ccm/deform/cardinal_spline.hpp>
#include <ccm/deform/deformer.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/dual_quaternion.hpp>
#include <ccm/deform/pose_space_samples.hpp>
#include <ccm/deform/procedural_bulge.hpp>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace ccm {

// How a sample cluster's correction follows the pose between its samples.
//  kCollapse: the correction seen at the sample, in the frame of the vertex's blended DQS
//    rotation, scaled by how far LBS collapses the vertex now against at the sample
//    (blend_collapse.hpp): zero at the bind pose, the sample at its pose, and in between
//    the part of the limb's radius that LBS loses, which is what an elbow sculpt restores.
//    One sample per cluster (the paper's case); a cluster with several uses kPoseSpaceRbf.
//  kPoseSpaceRbf: PSD's Gaussian RBF over the samples and the rest pose (eq. 3-4 with PSD's
//    interpolation). With one sample it does not follow the collapse: too much of the
//    correction at small bends, too little at large ones (docs/ccm.md has the figures).
enum class SampleBlend { kCollapse, kPoseSpaceRbf };

// The space the chains are interpolated in.
//  kBone: each knot is taken back to rest space by the inverse of its own blended DQS
//    transform, the chain's spline is built there, and each free vertex is placed by its own
//    blended DQS transform. The frame follows the bones, so a twist does not pull a chain
//    through the limb's axis, and a bend leaves nothing for the spline to cut. The sample
//    cluster's correction is stored over the same frame: what the sculpt adds to DQS's
//    shape, so a DQS-shaped sculpt adds nothing (docs/ccm.md).
//  kWorld: the paper's literal construction, the spline through the deformed knots in world
//    space, the free vertex's bind offset carried by its blended DQS rotation.
enum class SplineFrame { kBone, kWorld };
const char* to_string(SplineFrame frame);
// "bone" or "world"; nullopt for anything else.
std::optional<SplineFrame> spline_frame_from_string(std::string_view name);
const char* to_string(SampleBlend blend);
// "collapse" or "rbf" (the names to_string gives); nullopt for anything else.
std::optional<SampleBlend> sample_blend_from_string(std::string_view name);

struct CcmParams {
  double alpha = 1.0;     // 1 chord length (paper), 0.5 centripetal, 0 uniform
  double tension = -0.5;  // q in [-1, 1]
  // Eq. 1 divides one secant by (t_k+1 - t_k-1); on chord-length knots of unequal spacing
  // (the knot rings around a joint are one stride apart, the last ones before the blend zone
  // closer) that tilts the tangent across the corner and the spline cuts it. The non-uniform
  // Catmull-Rom tangent (Yuksel et al. 2009, the paper's ref. 14), scaled by the same
  // (1 - q), equals eq. 1 on evenly spaced knots and follows the limb on uneven ones: with
  // world-space splines through knot rings in the blend zone it keeps more volume than
  // eq. 1 (docs/ccm.md). It is the default; kPaper stays selectable (tangent_rule = "paper"
  // in a scenario) so a report can show the difference.
  TangentRule tangent_rule = kDefaultTangentRule;  // TangentRule::kNonUniform
  double bulge_amplitude = 0.15;                   // in units of Rig::limb_radius at full flexion
  double bulge_full_angle_deg = 120.0;  // angle at which the bulge reaches full amplitude
  // Pose-space Gaussian width of the sample clusters' RBF. Wider than PSD's default because
  // the paper's elbow has a single sample (90 degrees): 90 degrees keeps its correction
  // through full flexion instead of fading past the sample.
  double sample_rbf_width_deg = 90.0;
  SampleBlend sample_blend = SampleBlend::kCollapse;
  SplineFrame spline_frame = SplineFrame::kBone;
};

class ControlClusterMethod final : public Deformer {
 public:
  // Keeps a reference to `rig`. `cluster_samples` are whole-mesh shapes of which only the
  // kSample vertices are read. Throws InputError for bad parameters, a rig without a CCM
  // layout, or bad samples. Degenerate layouts (coincident knots, a free vertex with no knot
  // on one side of it or on no chain, sample clusters without samples) bind with a defined
  // fallback and a counted warning.
  ControlClusterMethod(const Rig& rig, const CcmParams& params,
                       std::vector<ShapeSample> cluster_samples);
  // The same with `layout` in place of rig.layout (an ablation on the same rig: without the
  // sample, without the free joint). It must have one kind per vertex of the rig.
  ControlClusterMethod(const Rig& rig, const CcmParams& params,
                       std::vector<ShapeSample> cluster_samples, CcmLayout layout);
  std::string_view name() const override { return "ccm"; }
  double bytes_per_vertex() const override;

  // Vertices a user must sculpt: the size of the sample clusters.
  std::size_t sample_vertices() const { return sample_cluster_size_; }
  // Free vertices placed on splines (excludes those that fell back to LBS, and under
  // SplineFrame::kBone those whose splines run through rigid knots only: they move with
  // their bone, which is where their spline would put them).
  std::size_t spline_vertices() const { return free_vertices_.size(); }
  std::size_t segment_count() const { return segment_count_; }
  const CcmParams& params() const { return params_; }

 private:
  // One free vertex on one chain, as a frame reads it (16 bytes): the Hermite basis is
  // evaluated from u in registers (HermiteBasis::at, the arithmetic binding used), and the
  // offset is kept apart, only where it is not zero. On a limb the chains run through their
  // vertices, so nearly every offset is zero, and adding a zero offset changes no bit (the
  // sums it would be added to are never -0).
  static constexpr std::uint32_t kNoOffset = 0xffffffffu;
  struct FreeBinding {
    std::uint32_t segment = 0;
    std::uint32_t offset = kNoOffset;  // index into detail_offsets_, or kNoOffset
    double u = 0.0;
  };

  // One chain segment a frame builds: the four knots its Hermite form reads, knots[1] and
  // knots[2] its ends, the outer ones replaced by phantom knots at a chain's ends.
  struct SegmentJob {
    std::array<std::uint32_t, 4> knots{};
    std::uint32_t slot = 0;  // in the frame's segment buffer
    bool phantom_before = false, phantom_after = false;
  };

  // A frame's chain segments coordinate by coordinate (12 columns of `count` doubles: start,
  // start_tangent, end, end_tangent, x y z each), so that a run of free vertices reading
  // consecutive segments loads each coordinate of several at once. The span is not kept.
  struct SegmentColumns {
    double* data = nullptr;
    std::size_t count = 0;
    const double* column(int c) const { return data + c * count; }
    void store(std::uint32_t slot, const HermiteSegment& segment) const;
    Vec3 point(std::uint32_t slot, const HermiteBasis& basis) const;  // segment.position(basis)
  };
  // Free vertices as runs [first, last) of free_vertices_ indices, none longer than a parallel
  // task. In a run with a frame (SplineFrame::kBone) the vertices are consecutive, each has
  // one binding without offset, the bindings read consecutive segments, and all are placed
  // by one transform: shared frame `frame`, or with kRigidRun set the matrix of bone
  // `frame & ~kRigidRun`. Pass 3 evaluates such a run as a loop over coordinates that the
  // compiler vectorises, with the operations (so the bits) of the vertex-by-vertex path.
  // A generated limb's free vertices are rings of such runs.
  static constexpr std::uint32_t kGeneralRun = 0xffffffffu;  // each vertex on its own
  static constexpr std::uint32_t kRigidRun = 0x80000000u;
  struct FreeRun {
    std::uint32_t first = 0, last = 0;
    std::uint32_t frame = kGeneralRun;
  };

  // The segment of `job` through `positions` (cardinal_segment, as the bind segments are),
  // so a frame reproduces the bind segments to the last bit.
  HermiteSegment job_segment(const SegmentJob& job, std::span<const Vec3> positions) const;
  void bind_free_vertices();
  void bind_collapse_blend(const ShapeSample& sample);
  // Pass 3 of a frame for free_runs_[first_run, last_run): each vertex placed by its chains,
  // in world space or (SplineFrame::kBone) in rest space then by its own blended DQS
  // transform (`rigid` for one influence, `shared` for a shared_frame_rows_ entry).
  void place_free_vertices(std::size_t first_run, std::size_t last_run,
                           const SegmentColumns& segments, std::span<const DualQuaternion> bone_dqs,
                           std::span<const Mat34> rigid,
                           std::span<const DualQuaternionSkinning::Frame> shared,
                           std::span<Vec3> out) const;
  void place_run(const FreeRun& run, const SegmentColumns& segments, std::span<const Mat34> rigid,
                 std::span<const DualQuaternionSkinning::Frame> shared, std::span<Vec3> out) const;
  // The procedural cluster: LBS plus the bulge along each vertex's deformed normal.
  void place_procedural(std::span<const Mat34> skinning, std::span<Vec3> out) const;
  // SplineFrame::kBone: free vertex i in rest space, the mean of its chains' points.
  Vec3 rest_point(std::size_t i, const SegmentColumns& segments) const;
  // SplineFrame::kBone: shared_frame_of_ and shared_frame_rows_ when they pay.
  void bind_shared_frames();
  // free_runs_, level1_run_begin_ and derived_knots_.
  void bind_free_runs();

  void deform_frame(const FrameInputs& frame, std::span<Vec3> out) const override;

  CcmLayout layout_;  // rig_.layout, or the ablation's layout
  CcmParams params_;
  std::size_t sample_cluster_size_ = 0;

  std::vector<std::uint32_t> lbs_vertices_;  // LBS clusters and every fallback
  // lbs_vertices_ as runs of consecutive vertices [first, last), none longer than a parallel
  // task: pass 1 walks them as LBS walks the mesh, without an index per vertex (a limb's
  // LBS vertices are whole rings, so runs are long). In a run with a bone every vertex has
  // that bone alone with weight 1, so pass 1 applies its matrix without reading the weights
  // (LBS's own shortcut for such a vertex, the same bits): most of a limb, and a third of
  // the bytes LBS reads per vertex. kBlendedRun: each vertex blends its own influences.
  static constexpr std::uint32_t kBlendedRun = 0xffffffffu;
  struct LbsRun {
    std::uint32_t first = 0, last = 0;
    std::uint32_t bone = kBlendedRun;
  };
  std::vector<LbsRun> lbs_runs_;
  PoseSpaceSamples sample_cluster_;  // displaced sample-cluster vertices
  // SampleBlend::kCollapse, per row of sample_cluster_.vertices(): the sample's correction
  // in the frame of the vertex's blended DQS rotation at the sample pose, and the vertex's
  // collapse there. Empty under kPoseSpaceRbf; a collapse of 0 (a vertex LBS does not
  // collapse at the sample pose, so nothing to scale by) marks a row that uses the RBF.
  std::vector<Vec3> collapse_offsets_;
  std::vector<double> collapse_at_sample_;

  std::vector<std::uint32_t> procedural_vertices_;
  std::vector<Vec3> procedural_normals_;  // bind normals
  std::vector<double> procedural_weights_;
  // procedural_vertices_ as LbsRuns over its indices [first, last), the vertices of a run
  // consecutive: with no push the one-bone runs are placed as pass 1 places its runs.
  std::vector<LbsRun> procedural_runs_;
  // Every bind normal has coordinates of at most 2 in magnitude (unit or zero) and every
  // weight is a number: what place_procedural needs to skip a zero push.
  bool procedural_normals_bounded_ = false;
  ProceduralBulge bulge_;
  int bulge_joint_ = -1;

  // Knots of every chain that has at least two, flat: spline chain c owns
  // chain_knots_[chain_knot_offsets_[c], chain_knot_offsets_[c + 1]) and its segment s is
  // segment chain_knot_offsets_[c] - c + s.
  std::vector<std::uint32_t> chain_knots_;
  std::vector<std::uint32_t> chain_knot_offsets_{0};
  // The segments some free vertex reads, in slot order: of chains whose knots are all
  // cluster vertices (level 0), and of those with derived end knots (level 1,
  // SplineChain::derived_end_knots), built after the level-0 free vertices. A frame builds
  // only these: between the knot rings of a limb most segments place no free vertex (those
  // move rigidly with their bone, see bind_free_vertices), and building them all was the
  // largest part of a frame.
  std::vector<SegmentJob> level0_segments_, level1_segments_;
  std::size_t read_segment_count_ = 0;  // slots [0, read_segment_count_) are read
  // free_vertices_[0, level1_begin_) have every binding on level-0 chains; the rest have at
  // least one on a level-1 chain and are placed after.
  std::size_t level1_begin_ = 0;
  // SplineFrame::kBone: cluster vertices (and LBS fallbacks) that are knots of a segment a
  // frame builds, taken back to rest space each frame.
  std::vector<std::uint32_t> rest_knots_;
  std::size_t segment_count_ = 0;
  std::vector<std::uint32_t> free_vertices_;
  std::vector<std::uint32_t> binding_offsets_;  // bindings of free_vertices_[i]: [o_i, o_i+1)
  std::vector<FreeBinding> bindings_;           // FreeBinding::segment is a slot of segment_buffer_
  // The non-zero offsets v0 - C_bind(u), in the bind frame (under SplineFrame::kWorld rotated
  // by the vertex's blended DQS rotation).
  std::vector<Vec3> detail_offsets_;
  // Slot in the frame's segment buffer of chain segment chain_knot_offsets_[c] - c + s, in
  // the order the free-vertex pass first reads them. Chains run across the vertex order (a
  // cylinder's chains run along it, its vertices ring by ring), so in chain order each free
  // vertex read a segment far from the last one; in this order they are read one after the
  // other and the chain pass scatters its writes instead, once per segment.
  std::vector<std::uint32_t> segment_slot_;
  std::vector<std::uint8_t> needs_frame_;  // per free vertex: any offset non-zero
  // SplineFrame::kBone, free vertices with several influences: where many share one
  // influence row (bitwise: the same bones and weights), that row's blended DQS transform is
  // computed once per frame and applied to each of them, which gives the bits their own
  // blend would (the same operations on the same numbers) without a normalisation per
  // vertex. Generated limbs weight by the position along the limb, so a ring shares a row;
  // painted weights rarely repeat, and then (fewer than four vertices per row) both are
  // empty and every vertex blends its own.
  std::vector<std::uint32_t> shared_frame_of_;    // per free vertex: its row's frame
  std::vector<std::uint32_t> shared_frame_rows_;  // per shared frame: a vertex of that row
  // free_runs_[0, level1_run_begin_) cover free_vertices_[0, level1_begin_), the rest the
  // level-1 free vertices.
  std::vector<FreeRun> free_runs_;
  std::size_t level1_run_begin_ = 0;
  // SplineFrame::kBone: level-0 free vertices (free_vertices_ indices) that are knots of a
  // level-1 segment, taken to rest space after the level-0 free vertices are placed.
  std::vector<std::uint32_t> derived_knots_;
  // The per-frame chain segments, kept between frames so a frame does not allocate and zero
  // them again (a single-threaded fill that cost more than the spline pass). A concurrent
  // deform() that finds the buffer taken uses its own.
  mutable std::mutex segment_buffer_mutex_;
  mutable std::vector<double> segment_buffer_;  // SegmentColumns of read_segment_count_
  mutable std::vector<Vec3> rest_buffer_;       // kBone: rest-space knots, indexed by vertex
  bool any_frame_ = false;                      // some needs_frame_ entry is set
};

}  // namespace ccm
