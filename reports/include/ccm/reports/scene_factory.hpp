#pragma once
// Turns a scenario's scene description into a kernel Scene (generated or imported).
#include <ccm/core/scene.hpp>
#include <ccm/core/warnings.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm/rigging/limb_layout_options.hpp>

namespace ccm::reports {

// Throws InputError naming the scene (and the file, for imported rigs) on bad parameters.
// Import warnings (normalised weights, LBS fallbacks, ...) are added to `warnings`.
Scene build_scene(const SceneSpec& spec, WarningLog* warnings = nullptr);
// The same with the generated limbs' CCM layout as `layout` says (imported rigs keep theirs).
Scene build_scene(const SceneSpec& spec, const LimbLayoutOptions& layout,
                  WarningLog* warnings = nullptr);

// The bend pose of `scene`'s first joint at `angle_deg`, exactly as the scene's own bend
// animation poses it (used for PSD and CCM sample shapes).
Pose bend_pose(const Scene& scene, double angle_deg);

}  // namespace ccm::reports
