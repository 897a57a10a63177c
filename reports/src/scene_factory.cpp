#include <fmt/format.h>

#include <ccm/kernel/arm_scene.hpp>
#include <ccm/kernel/cylinder_scene.hpp>
#include <ccm/kernel/joint_bend_sweep.hpp>
#include <ccm/kernel/rig_import.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <map>
#include <stdexcept>
#include <utility>

namespace ccm::reports {
namespace {

// An edge that more than two triangles share, or two share in the same direction, has no
// half-edge structure: CGAL's ARAP deformation (which every run measures against) refuses it.
void reject_non_manifold_edges(const Mesh& mesh, const std::string& source) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const Triangle& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [edge, n] : directed) {
    const auto reverse = directed.find({edge.second, edge.first});
    const int faces = n + (reverse == directed.end() ? 0 : reverse->second);
    if (faces > 2)
      throw InputError(fmt::format(
          "{}: non-manifold edge between vertices {} and {}: {} triangles share it (at most two "
          "can); the ARAP reference cannot deform such a mesh",
          source, edge.first, edge.second, faces));
    if (n > 1)
      throw InputError(fmt::format(
          "{}: the triangles on the edge between vertices {} and {} disagree on orientation; "
          "the ARAP reference cannot deform such a mesh",
          source, edge.first, edge.second));
  }
}

}  // namespace

Scene build_scene(const SceneSpec& spec, WarningLog* warnings) {
  return build_scene(spec, LimbLayoutOptions{}, warnings);
}

Scene build_scene(const SceneSpec& spec, const LimbLayoutOptions& layout, WarningLog* warnings) {
  try {
    Scene scene;
    switch (spec.kind) {
      case SceneKind::kCylinder: {
        CylinderParams params;
        params.rings = spec.rings;
        params.segments = spec.segments;
        params.bend_first_deg = spec.bend.first_deg;
        params.bend_last_deg = spec.bend.last_deg;
        params.bend_step_deg = spec.bend.step_deg;
        if (spec.blend_half_width > 0.0) params.blend_half_width = spec.blend_half_width;
        params.layout = layout;
        scene = make_cylinder_scene(params);
        break;
      }
      case SceneKind::kArm: {
        ArmParams params;
        params.rings = spec.rings;
        params.segments = spec.segments;
        params.bend_first_deg = spec.bend.first_deg;
        params.bend_last_deg = spec.bend.last_deg;
        params.bend_step_deg = spec.bend.step_deg;
        params.twist_first_deg = spec.twist.first_deg;
        params.twist_last_deg = spec.twist.last_deg;
        params.twist_step_deg = spec.twist.step_deg;
        if (spec.blend_half_width > 0.0)
          params.elbow_blend_half_width = params.wrist_blend_half_width = spec.blend_half_width;
        params.layout = layout;
        scene = make_arm_scene(params);
        break;
      }
      case SceneKind::kRig: {
        RigImportOptions options;
        options.mesh_name = spec.rig_mesh;
        options.scale = spec.rig_scale;
        options.frame_rate = spec.rig_frame_rate;
        RiggingOptions rigging;
        rigging.sweep.joints = spec.rig_joints;
        rigging.sweep.first_deg = spec.bend.first_deg;
        rigging.sweep.last_deg = spec.bend.last_deg;
        rigging.sweep.step_deg = spec.bend.step_deg;
        scene = import_and_complete_rig(spec.rig_path, options, rigging, warnings);
        // The ARAP reference every run measures against cannot deform a non-manifold mesh:
        // say so here, naming the file, rather than from deep inside the run.
        reject_non_manifold_edges(scene.rig.bind_mesh, spec.rig_path.string());
        // A generated sweep asked for by name, even though the file has clips of its own.
        if (spec.rig_animation == "bend" && !scene.find_animation("bend"))
          scene.animations.push_back(joint_bend_sweep(scene.rig, rigging.sweep));
        break;
      }
    }
    scene.name = spec.name;
    return scene;
  } catch (const std::invalid_argument& error) {
    throw InputError(fmt::format("scene '{}': {}", spec.name, error.what()));
  }
}

Pose bend_pose(const Scene& scene, double angle_deg) {
  const Rig& rig = scene.rig;
  if (rig.joints.empty())
    throw InputError(fmt::format(
        "scene '{}': the rig has no joint (no two weighted bones share a triangle), so PSD and "
        "CCM have no pose to take a sample at; run it with --methods lbs,dqs",
        scene.name));
  GeneratedBendSweep sweep;
  sweep.joints = {rig.joints.front().name};
  sweep.first_deg = angle_deg;
  sweep.last_deg = angle_deg;
  sweep.step_deg = 1.0;
  return joint_bend_sweep(rig, sweep).frames.front().pose;
}

}  // namespace ccm::reports
