#include "matrix_plan.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <ccm/reports/shard_plan.hpp>

namespace ccm::reports::detail {
namespace {

std::vector<std::string> selected_methods(const Scenario& scenario, const RunOptions& options) {
  if (options.methods.empty()) return scenario.methods;
  const auto& known = known_methods();
  for (const std::string& method : options.methods)
    if (std::find(known.begin(), known.end(), method) == known.end())
      throw UsageError(
          fmt::format("--methods: '{}' is not a method ({})", method, fmt::join(known, ", ")));
  return options.methods;
}

std::vector<const SceneSpec*> selected_scenes(const Scenario& scenario, const RunOptions& options) {
  std::vector<const SceneSpec*> scenes;
  std::set<std::string> not_found(options.scenes.begin(), options.scenes.end());
  for (const SceneSpec& spec : scenario.scenes)
    if (options.scenes.empty() || not_found.erase(spec.name)) scenes.push_back(&spec);
  if (!not_found.empty())
    throw UsageError(fmt::format("--scenes: no scene named '{}' in scenario {}", *not_found.begin(),
                                 scenario.source));
  return scenes;
}

std::vector<std::string> animation_names(const SceneSpec& spec, const Scene& scene) {
  if (spec.kind != SceneKind::kRig) return spec.animations;
  if (scene.animations.empty())
    throw InputError(fmt::format("scene '{}': the rig has no animation", spec.name));
  if (spec.rig_animation.empty()) return {scene.animations.front().name};
  return {spec.rig_animation};
}

// What makes two shards parts of the same run: the scenario text, the scenes it expanded
// to, the methods and whether images were rendered.
std::string matrix_fingerprint(const Scenario& scenario, const std::vector<std::string>& methods,
                               const std::vector<const SceneSpec*>& specs, bool render) {
  std::string text = scenario.text;
  text += fmt::format("\nmethods={}\nrender={}\n", fmt::join(methods, ","), render);
  for (const SceneSpec* spec : specs)
    text += fmt::format("scene={} rig={} animation={}\n", spec->name, spec->rig_path.string(),
                        spec->rig_animation);
  return fingerprint(text);
}

}  // namespace

std::vector<std::string> MatrixPlan::methods_of(const std::string& scene) const {
  std::vector<std::string> found;
  for (const std::string& method : methods)
    for (const WorkUnit& unit : units)
      if (unit.scene == scene && unit.method == method &&
          is_selected(unit.scene, unit.method, unit.animation)) {
        found.push_back(method);
        break;
      }
  return found;
}

std::vector<std::string> MatrixPlan::methods_of(const std::string& scene,
                                                const std::string& animation) const {
  std::vector<std::string> found;
  for (const std::string& method : methods_of(scene))
    if (is_selected(scene, method, animation)) found.push_back(method);
  return found;
}

MatrixPlan plan_matrix(const Scenario& scenario, const RunOptions& options) {
  MatrixPlan plan;
  plan.methods = selected_methods(scenario, options);
  plan.specs = selected_scenes(scenario, options);
  for (const SceneSpec* spec : plan.specs) {
    PlannedScene planned;
    planned.spec = spec;
    try {
      planned.scene = build_scene(*spec, &planned.import_warnings);
      planned.animations = animation_names(*spec, planned.scene);
    } catch (const InputError& error) {
      if (spec->library.empty()) throw;
      plan.failed.push_back({spec->name, spec->rig_path.string(), error.what()});
      continue;
    }
    const Scene& scene = plan.scenes.emplace_back(std::move(planned)).scene;
    for (const std::string& name : plan.scenes.back().animations) {
      const Animation* animation = scene.find_animation(name);
      if (!animation)
        throw InputError(fmt::format("scene '{}': no animation named '{}'", spec->name, name));
      for (const std::string& method : plan.methods)
        plan.units.push_back({scene.name, method, name, scene.rig.bind_mesh.vertex_count(),
                              animation->frames.size()});
    }
  }
  for (const WorkUnit& unit : plan.units) plan.selected.insert(unit.key());
  return plan;
}

void select_units(MatrixPlan& plan, const Scenario& scenario, const RunOptions& options,
                  Report& report) {
  if (options.shard) {
    if (!options.shard_manifest) throw LogicError("run_matrix: a shard run needs a shard manifest");
    assign_shards(plan.units, options.shard->count);
    ShardManifest& manifest = *options.shard_manifest;
    manifest.index = options.shard->index;
    manifest.count = options.shard->count;
    manifest.scenario_hash = matrix_fingerprint(scenario, plan.methods, plan.specs, options.render);
    manifest.render = options.render;
    manifest.methods = plan.methods;
    manifest.views = scenario.images.views;
    manifest.units = plan.units;
    report.shard = ShardMark{manifest.index, manifest.count, manifest.scenario_hash};
  }
  plan.selected.clear();
  plan.total_steps = 0;
  for (const WorkUnit& unit : plan.units) {
    if (options.shard && unit.shard != options.shard->index) continue;
    plan.selected.insert(unit.key());
    // Deform and validate every frame, and render it.
    plan.total_steps += unit.frames * (2 + (options.render ? 1 : 0));
  }
  // The reference step of each scene and animation the run computes.
  std::set<std::string> selected_animations;
  for (const WorkUnit& unit : plan.units)
    if (plan.selected.count(unit.key()) &&
        selected_animations.insert(unit.scene + "/" + unit.animation).second)
      plan.total_steps += unit.frames;
}

}  // namespace ccm::reports::detail
