#include <fmt/format.h>

#include <ccm/core/mesh_edges.hpp>
#include <ccm/io/rig_import.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <ccm/rigging/joint_bend_sweep.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <optional>
#include <utility>

namespace ccm::reports {
namespace {

// An edge that more than two triangles share, or two share in the same direction, has no
// half-edge structure: CGAL's ARAP deformation (which every run measures against) refuses it.
// The edge named is the first bad one in (from, to) order of its sides' directions.
void reject_non_manifold_edges(const Mesh& mesh, const std::string& source) {
  struct BadSide {
    std::pair<std::uint32_t, std::uint32_t> edge;  // (from, to)
    std::uint32_t same_way, faces;
  };
  std::optional<BadSide> first;
  for (const MeshEdge& e : mesh_edges(mesh.triangles)) {
    const std::uint32_t faces = e.sides_a_to_b + e.sides_b_to_a;
    for (const BadSide& side :
         {BadSide{{e.a, e.b}, e.sides_a_to_b, faces}, BadSide{{e.b, e.a}, e.sides_b_to_a, faces}})
      if (side.same_way > 0 && (faces > 2 || side.same_way > 1) &&
          (!first || side.edge < first->edge))
        first = side;
  }
  if (!first) return;
  const auto [from, to] = first->edge;
  if (first->faces > 2)
    throw InputError(fmt::format(
        "{}: non-manifold edge between vertices {} and {}: {} triangles share it (at most two "
        "can); the ARAP reference cannot deform such a mesh",
        source, from, to, first->faces));
  throw InputError(fmt::format(
      "{}: the triangles on the edge between vertices {} and {} disagree on orientation; "
      "the ARAP reference cannot deform such a mesh",
      source, from, to));
}

// The generators' parameters as the scene's spec sets them; the rest keep their defaults.
CylinderParams cylinder_params(const SceneSpec& spec, const LimbLayoutOptions& layout) {
  CylinderParams params;
  params.rings = spec.rings;
  params.segments = spec.segments;
  params.bend_first_deg = spec.bend.first_deg;
  params.bend_last_deg = spec.bend.last_deg;
  params.bend_step_deg = spec.bend.step_deg;
  if (spec.blend_half_width > 0.0) params.blend_half_width = spec.blend_half_width;
  params.layout = layout;
  return params;
}

ArmParams arm_params(const SceneSpec& spec, const LimbLayoutOptions& layout) {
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
  return params;
}

RigImportOptions rig_import_options(const SceneSpec& spec) {
  RigImportOptions options;
  options.mesh_name = spec.rig_mesh;
  options.scale = spec.rig_scale;
  options.frame_rate = spec.rig_frame_rate;
  return options;
}

// How an imported rig is completed: the generated bend sweep over the scenario's joints.
RiggingOptions rigging_options(const SceneSpec& spec) {
  RiggingOptions rigging;
  rigging.sweep.joints = spec.rig_joints;
  rigging.sweep.first_deg = spec.bend.first_deg;
  rigging.sweep.last_deg = spec.bend.last_deg;
  rigging.sweep.step_deg = spec.bend.step_deg;
  return rigging;
}

// A generator's refusal of its parameters names the parameter, not the scene: add the
// scene's name. (An imported rig's errors name its file already.)
template <typename Generate>
Scene generated_scene(const SceneSpec& spec, Generate generate) {
  try {
    return generate();
  } catch (const InputError& error) {
    throw InputError(fmt::format("scene '{}': {}", spec.name, error.what()));
  }
}

}  // namespace

Scene build_scene(const SceneSpec& spec, WarningLog* warnings) {
  return build_scene(spec, LimbLayoutOptions{}, warnings);
}

Scene build_scene(const SceneSpec& spec, const LimbLayoutOptions& layout, WarningLog* warnings) {
  Scene scene;
  switch (spec.kind) {
    case SceneKind::kCylinder:
      scene =
          generated_scene(spec, [&] { return make_cylinder_scene(cylinder_params(spec, layout)); });
      break;
    case SceneKind::kArm:
      scene = generated_scene(spec, [&] { return make_arm_scene(arm_params(spec, layout)); });
      break;
    case SceneKind::kRig: {
      const RiggingOptions rigging = rigging_options(spec);
      scene = import_and_complete_rig(spec.rig_path, rig_import_options(spec), rigging, warnings);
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
