#pragma once
// A scenario: which scenes, methods, poses and images a run covers, and the thresholds that
// judge it. Read from TOML (toml++), where every node carries its source line, so that an
// error names the file, the line and the key.
#include <ccm/kernel/errors.hpp>
#include <filesystem>
#include <map>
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
};

struct CcmSettings {
  double alpha = 1.0;
  double tension = -0.5;
  std::string tangent_rule = "non_uniform";  // or "paper": eq. 1 as printed (see ccm.hpp)
  double bulge_amplitude = 0.15;
  double sample_bend_deg = 90.0;
  // How the sample cluster's correction follows the pose: "collapse" (scaled by LBS's
  // collapse of each vertex) or "rbf" (PSD's pose-space RBF); see SampleBlend in ccm.hpp.
  std::string sample_blend = "collapse";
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
  double cell_size = 0.3;                     // kind = "elastic": tet size, limb radii
};

struct PsdSettings {
  std::vector<double> sample_bends_deg{45.0, 90.0, 135.0};
};

struct ImageSettings {
  int width = 512;
  int height = 512;
  std::vector<std::string> views{"side"};
};

struct CheckSettings {
  double max_volume_loss = 0.05;
  int max_self_intersection_frames = 0;
  double max_rms_to_reference = 0.10;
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
  SampleSettings samples;
  ReferenceSettings reference;
  ImageSettings images;
  CheckSettings checks;
  Tolerances tolerances;
};

inline constexpr std::string_view kBuiltInSource = "<built-in default>";

// The methods the suite knows, in report order.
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
