#pragma once
// Skinned rigs from any file Assimp reads (glTF 2.0, FBX, Collada, DirectX .x, ...): the
// file's own content only, as a scene (mesh, skeleton, weights, clips). What a deformer or a
// validator needs on top of it (joints, limb radius, CCM layout, a default clip) is
// complete_rig's work (rig_completion.hpp); import_and_complete_rig does both. What the
// import does, step by step, is in docs/rigs.md.
#include <ccm/core/scene.hpp>
#include <ccm/core/skin_weights.hpp>
#include <ccm/core/warnings.hpp>
#include <ccm/rigging/rig_completion.hpp>
#include <filesystem>
#include <string>

namespace ccm {

struct RigImportOptions {
  std::string mesh_name;     // empty: merge every mesh of the file into one rig
  double frame_rate = 30.0;  // clips are sampled at this rate, first and last key included
  double scale = 1.0;        // uniform scale applied to positions and translations
  WeightPolicy weights = WeightPolicy::kNormalise;
  // Weld coincident vertices whose influences agree (closes UV and normal seams, so that
  // volumes can be measured). Off keeps the file's vertices one for one.
  bool weld_vertices = true;
  // The file is parsed and converted in a forked child process (Assimp is a large parser we
  // do not own: a file that crashes it, or makes it exhaust memory or time, must cost one
  // InputError, not the process). The child may map this much memory beyond what the
  // process had when it forked (0: no limit), and take this long (wall clock) before it is
  // killed.
  std::size_t child_memory_limit_mib = 8192;
  double child_time_limit_s = 120.0;
  // Off only to measure the child's cost or to debug the importer in one process: a file
  // that crashes Assimp then takes the process down with it.
  bool isolate = true;
};

// The mesh (triangulated; coincident vertices welded only where their skinning agrees), the
// bone hierarchy with its bind (offset) matrices, per-vertex weights and the file's clips
// sampled at the frame rate (none when the file has none). The rig has no joints and no CCM
// layout yet, and its limb radius is the default.
// Throws InputError naming the file when the importer's child process dies on it ("the
// importer died on this file: signal 6 ..."), runs out of its memory or time, when it is
// missing or unreadable, has no mesh (or none
// called `mesh_name`), an empty mesh, a non-finite clip key, or bad weights under
// WeightPolicy::kStrict. Counted warnings: "weights_normalised", "bind_mismatch" (meshes that
// disagree on a bone's bind), "bone_without_node" (a bone no node of the hierarchy carries:
// its vertices stay static under the mesh's node), and the skipped or dropped parts.
Scene import_rig_scene(const std::filesystem::path& file, const RigImportOptions& options = {},
                       WarningLog* warnings = nullptr);

// import_rig_scene, then complete_rig naming the file: a scene every method can run.
Scene import_and_complete_rig(const std::filesystem::path& file,
                              const RigImportOptions& import_options = {},
                              const RiggingOptions& rigging_options = {},
                              WarningLog* warnings = nullptr);

}  // namespace ccm
