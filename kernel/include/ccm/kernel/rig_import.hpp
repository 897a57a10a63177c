#pragma once
// Skinned rigs from any file Assimp reads (glTF 2.0, FBX, Collada, DirectX .x, ...): the mesh
// (triangulated; coincident vertices welded only where their skinning agrees), the bone
// hierarchy with its bind (offset) matrices, per-vertex weights, the file's animation clips
// sampled at a frame rate, the joints the validators measure and an automatic CCM layout.
#include <ccm/kernel/auto_ccm_layout.hpp>
#include <ccm/kernel/joint_bend_sweep.hpp>
#include <ccm/kernel/joint_estimation.hpp>
#include <ccm/kernel/scene.hpp>
#include <ccm/kernel/skin_weights.hpp>
#include <ccm/kernel/warnings.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace ccm {

struct RigImportOptions {
  std::string mesh_name;     // empty: merge every mesh of the file into one rig
  double frame_rate = 30.0;  // clips are sampled at this rate, first and last key included
  double scale = 1.0;        // uniform scale applied to positions and translations
  WeightPolicy weights = WeightPolicy::kNormalise;
  // Weld coincident vertices whose influences agree (closes UV and normal seams, so that
  // volumes can be measured). Off keeps the file's vertices one for one.
  bool weld_vertices = true;
  AutoLayoutOptions layout;
  // Animations: the file's clips sampled at frame_rate; without any, this sweep as "bend";
  // without joints either, one bind-pose frame called "bind".
  GeneratedBendSweep sweep;
};

// Throws InputError naming the file when it is missing or unreadable, has no mesh (or none
// called `mesh_name`), an empty mesh, or bad weights under WeightPolicy::kStrict. Joints
// come from estimate_joints, the layout from build_auto_ccm_layout(options.layout). Counted
// warnings: "weights_normalised", "bind_mismatch" (meshes that disagree on a bone's bind),
// "ccm_lbs_fallback", "bone_without_node" (a bone no node of the hierarchy carries: its
// vertices stay static under the mesh's node).
Scene import_rig_scene(const std::filesystem::path& file, const RigImportOptions& options = {},
                       WarningLog* warnings = nullptr);

}  // namespace ccm
