#pragma once
// Preparing a rig that came without annotations (an imported file) for the suite: the joints
// the validators measure, the limb radius distances are reported in, an automatic CCM layout,
// and a default clip when the scene has none. Kept apart from the file import, so that a rig
// from any source can be completed and the import stays free of deformer set-up.
#include <ccm/core/scene.hpp>
#include <ccm/core/warnings.hpp>
#include <ccm/rigging/auto_ccm_layout.hpp>
#include <ccm/rigging/joint_bend_sweep.hpp>
#include <string>

namespace ccm {

struct RiggingOptions {
  AutoLayoutOptions layout;
  // A scene without clips gets this sweep as "bend"; without joints either, one bind-pose
  // frame called "bind".
  GeneratedBendSweep sweep;
};

// Sets scene.rig's joints (estimate_joints), limb radius (the median joint bind radius, or a
// share of the mesh's size when there is none or it is negligible) and layout
// (build_auto_ccm_layout), adds the default clip, and validates the rig. `source` names the
// rig's origin (the file) in messages and warnings.
// Throws InputError on a user cluster group that does not fit the rig or a sweep joint that
// does not exist. Counted warnings: "ccm_lbs_fallback".
void complete_rig(Scene& scene, const RiggingOptions& options, const std::string& source,
                  WarningLog* warnings = nullptr);

}  // namespace ccm
