#pragma once
// How much memory a generated scene's run needs, estimated from the scenario alone so that
// an absurd resolution (rings = 10^9) is refused while parsing, before anything is allocated.
#include <cstdint>

namespace ccm::reports {

struct SceneSpec;

// Runs estimated above this are refused (ScenarioError naming the key, its value and the
// bytes needed) unless the scenario's [limits] max_run_gib raises it. Fixed, not a fraction of
// this machine's memory, so that a scenario is valid or not wherever it runs.
inline constexpr double kMaxRunBytes = 8.0 * 1024 * 1024 * 1024;

// Vertices of a generated (cylinder or arm) scene: rings x segments + 2 cap centres.
double generated_vertex_count(const SceneSpec& scene);
// Frames of the longest animation the scene runs.
double longest_animation_frames(const SceneSpec& scene);
// Peak bytes of running `methods` methods on a generated scene: every method's deformed
// frames and the reference shapes are held until the animation is written, plus the
// per-vertex state of the scene, the bound methods, the ARAP solvers and the validator.
double estimated_run_bytes(const SceneSpec& scene, std::size_t methods);

}  // namespace ccm::reports
