#pragma once
// A scenario: which scenes, methods, poses and images a run covers, and the thresholds that
// judge it. Read from TOML (toml++), where every node carries its source line, so that an
// error names the file, the line and the key.
#include <ccm/core/errors.hpp>
#include <ccm/deform/cardinal_spline.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/cor_centers.hpp>
#include <ccm/deform/ddm.hpp>
#include <ccm/rigging/limb_layout_options.hpp>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::reports {

// Bad scenario input: the message is "file:line:column: key 'a.b': problem".
struct ScenarioError : InputError {
  using InputError::InputError;
};

struct AngleSweepSpec {
  double first_deg = 0.0;
  double last_deg = 150.0;
  double step_deg = 10.0;
};

enum class SceneKind { kCylinder, kArm, kRig };

struct SceneSpec {
  std::string name;
  SceneKind kind = SceneKind::kCylinder;
  int rings = 64;
  int segments = 48;
  std::vector<std::string> animations;  // cylinder: bend; arm: bend, twist, bend+twist
  AngleSweepSpec bend;
  AngleSweepSpec twist{0.0, 180.0, 15.0};
  std::filesystem::path rig_path;       // kind = rig
  std::string rig_animation;            // kind = rig: a clip name, empty for the first clip, or
                                        // "bend" for a generated sweep of `rig_joints` (`bend`)
  std::string rig_mesh;                 // kind = rig: one mesh of the file, empty to merge all
  std::vector<std::string> rig_joints;  // kind = rig: joints of the generated sweep (all)
  double rig_scale = 1.0;
  double rig_frame_rate = 30.0;
  // kind = rig from a `kind = "rig_library"` entry: the library's folder or list file. Such
  // a rig that cannot be read is a failed scene of the report (with the reason); the rest
  // run. Empty: a scene of its own, whose failure fails the run.
  std::string library;
  bool library_is_list = false;  // while parsing: `list` (else `folder`)
  // Generated scenes: the half-width of every joint's weight blend zone; 0 keeps the scene's
  // own default (cylinder 0.35, arm 0.3).
  double blend_half_width = 0.0;
};

// The [ccm] table, its names already parsed into the kernel's enums (scenario.cpp refuses a
// name they do not know, at its line), so the method factory only copies them.
struct CcmSettings {
  double alpha = 1.0;
  double tension = -0.5;
  TangentRule tangent_rule = TangentRule::kNonUniform;  // or kPaper: eq. 1 as printed (ccm.hpp)
  // 0: the paper's Fig. 2 comparison is without bulging; method "ccm_bulge" (the Fig. 3
  // sheet) uses fig3_bulge_amplitude.
  double bulge_amplitude = 0.0;
  double fig3_bulge_amplitude = 0.15;
  double sample_bend_deg = 90.0;
  SplineFrame spline_frame = SplineFrame::kBone;  // or kWorld: the paper's literal construction
  // The generated limbs' layout (limb_layout_options.hpp): knot rule "rigid" (LBS knots where
  // the largest weight is >= knot_min_weight, the joint free) or "blend_rings".
  KnotRule knot_rule = KnotRule::kRigid;
  double knot_min_weight = 0.99;
  int lbs_ring_stride = 4;
  int ring_chain_reach = 6;  // 0: column chains only
  // How the sample cluster's correction follows the pose: "collapse" (scaled by LBS's
  // collapse of each vertex) or "rbf" (PSD's pose-space RBF); see SampleBlend in ccm.hpp.
  SampleBlend sample_blend = SampleBlend::kCollapse;
};

// Where the sample shapes of PSD and of CCM's sample cluster come from (the shapes an artist
// would sculpt). "reference": the reference shape of the sample pose (the default: the
// elastic reference keeps the elbow's volume and thickness); "dqs": the dual-quaternion pose
// (the stand-in while the reference was the folding surface ARAP; README: where this departs).
struct SampleSettings {
  std::string source = "reference";
};

// The ground truth of every distance metric (docs/validators.md). "elastic": the volumetric,
// near-incompressible solve with rigid bone cores and contact (ElasticReference);
// "surface_arap": CGAL's surface ARAP with rigid controls (ArapReference; folds the inner
// elbow, kept for comparison); "meshes": one user-supplied mesh file per frame (sculpts), in
// frame order, for a scenario with one scene and one animation.
struct ReferenceSettings {
  std::string kind = "elastic";
  std::vector<std::filesystem::path> meshes;  // kind = "meshes", relative to the scenario file
  // Seconds one reference solve (a scene's clip, or one sample pose) may take, solver build
  // included, before its frames are left without reference (reason "reference_budget"; the
  // methods still run). Elastic and surface ARAP; not part of the cache key.
  double budget_s = 120.0;
  double cell_size = 0.5;  // kind = "elastic": largest tet, limb radii
  // kind = "elastic": the solver's settings (ElasticOptions documents each), part of the
  // cache key. Defaults are ElasticOptions' own.
  double core_radius = 0.4;
  double core_stop = 0.6;
  double poisson_ratio = 0.49;
  double contact_gap = 0.01;
  double contact_reach = 3.0;
  double contact_stiffness = 1000.0;
  double solve_reach = 4.0;
  double max_step_deg = 10.0;
  int max_iterations = 40;
  double tolerance = 1e-10;
};

struct PsdSettings {
  std::vector<double> sample_bends_deg{45.0, 90.0, 135.0};
};

struct ImageSettings {
  int width = 512;
  int height = 512;
  std::vector<std::string> views{"side"};
};

// The frames a check or claim looks at: those of the listed animations (all when empty)
// whose pose lies in [from, through], in degrees for generated sweeps and seconds for clips.
struct FrameRange {
  double from = -std::numeric_limits<double>::infinity();
  double through = std::numeric_limits<double>::infinity();
  std::vector<std::string> animations;

  bool bounded() const { return std::isfinite(from) || std::isfinite(through); }
};

// A limit on one metric per scene x method; a check whose `max` is unset is not run.
struct LimitCheck {
  std::optional<double> max;
  FrameRange range;
};

// A check the scenario knows fails for a method (LBS's volume loss, by design): reported as
// an expected failure (amber) with the reason, and as an unexpected pass if it starts passing.
struct ExpectedFailure {
  std::string check;   // a LimitCheck's name: "volume", "self_intersections_vs_reference", ...
  std::string method;  // a known method
  std::string scene;   // empty: every scene
  std::string reason;
};

struct CheckSettings {
  // Absolute: worst |volume_ratio - 1|.
  LimitCheck volume{0.05, {}};
  // Absolute: frames with any self-intersecting face pair (off unless set: rigid tubes bent
  // by theta overlap within r tan(theta / 2) of the joint, so every method has some).
  LimitCheck self_intersection_frames;
  // Relative to the reference: worst surface_distance_rms (the shape distance), limb radii.
  LimitCheck distance_to_reference{0.10, {}};
  // Relative to LBS: a method's worst |volume_ratio - 1| over its worst frames as a fraction
  // of LBS's at the same frames (methods other than LBS).
  LimitCheck volume_loss_vs_lbs;
  // Relative to the reference: self-intersecting pairs beyond the reference's own, per frame.
  LimitCheck self_intersections_vs_reference;
  std::vector<ExpectedFailure> expected;
};

// The limit checks by name, as [checks.<name>] and [[checks.expected]] spell them.
const std::vector<std::string>& limit_check_names();
// Throws LogicError for a name not in limit_check_names() (the caller's names come from it).
LimitCheck& limit_check(CheckSettings& settings, std::string_view name);
const LimitCheck& limit_check(const CheckSettings& settings, std::string_view name);

// A claim of the paper (or one the suite adds), checked on the run's own numbers per scene.
enum class ClaimKind {
  // Each of `methods` keeps |volume_ratio - 1| <= max_loss, and loses less than `against`
  // (when given) at every frame where `against` loses any.
  kVolumeKept,
  // Each of `methods` needs at most max_vertices sculpted vertices, fewer than `against`.
  kFewerSampleVertices,
  // Each of `methods` keeps the joint wider than `against` (joint_min_distance_ratio) at
  // every frame.
  kLessCollapse,
  // Each of `methods` forms a crease: max_dihedral_deg >= min_dihedral_deg at every frame,
  // with no more self-intersecting pairs than the reference's own plus max_extra_pairs.
  kCusp,
  // Each of `methods` keeps its volume_ratio within max_loss of `against`'s and has no more
  // self-intersecting pairs than `against` at every frame (CoR under twist, against DQS).
  kVolumeLike,
  // Each of `methods` folds the joint less than `against`: a smaller max_dihedral_deg at
  // every frame (DDM against LBS).
  kSmootherJoint,
};
const char* to_string(ClaimKind kind);
std::optional<ClaimKind> claim_kind_from_string(std::string_view name);

struct ClaimSpec {
  std::string id;
  std::string statement;
  ClaimKind kind = ClaimKind::kVolumeKept;
  std::vector<std::string> methods;
  std::string against;              // the method compared with; empty: none
  std::vector<std::string> scenes;  // empty: every scene
  FrameRange range;
  double max_loss = 0.01;          // volume_kept; volume_like: largest volume_ratio difference
  int max_vertices = 4;            // fewer_sample_vertices
  double min_dihedral_deg = 60.0;  // cusp
  int max_extra_pairs = 0;         // cusp
};

// Which way a metric improves, so `compare` can tell a regression from an improvement.
enum class Better { kLower, kHigher, kCloserToOne, kEqual };
const char* to_string(Better better);

struct MetricTolerance {
  double absolute = 0.0;
  double relative = 0.0;
  Better better = Better::kEqual;
};

// idiff's thresholds (see renderers' image comparison).
struct ImageTolerance {
  double fail = 0.02;
  double fail_percent = 0.5;
  double hard_fail = 0.5;
  double warn = 0.01;
};

struct Tolerances {
  std::map<std::string, MetricTolerance> metrics;
  ImageTolerance images;
};

struct Scenario {
  std::string name;
  std::string source;  // the file it came from, or "<built-in default>"
  std::string text;    // the TOML text, kept verbatim in report.json
  std::vector<std::string> methods;
  std::vector<SceneSpec> scenes;
  CcmSettings ccm;
  PsdSettings psd;
  CorParams cor;  // [cor]: Optimized Centers of Rotation (cor_centers.hpp)
  DdmParams ddm;  // [ddm]: Direct Delta Mush (ddm.hpp)
  SampleSettings samples;
  ReferenceSettings reference;
  ImageSettings images;
  CheckSettings checks;
  std::vector<ClaimSpec> claims;  // [[claim]], in the order written
  Tolerances tolerances;
};

inline constexpr std::string_view kBuiltInSource = "<built-in default>";

// The methods the suite knows, in report order: method_names() of method_table.hpp.
const std::vector<std::string>& known_methods();

// Parses TOML text; `source` names it in errors. Throws ScenarioError.
Scenario parse_scenario(std::string_view text, const std::string& source);
// Reads and parses a file. Throws ScenarioError (also when the file cannot be read).
Scenario load_scenario(const std::filesystem::path& path);
// The scenario compiled into the binary (scenarios/default.toml).
Scenario default_scenario();
std::string_view default_scenario_text();

// A tolerances file for `compare --tolerances`: the [tolerances] table of a scenario file.
Tolerances load_tolerances(const std::filesystem::path& path);

}  // namespace ccm::reports
