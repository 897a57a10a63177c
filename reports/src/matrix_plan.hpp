#pragma once
// The plan of a run, made once before any frame: the scenes built (bad input fails before any
// long computation), their animations, the (scene, animation, method) units in report order,
// a shard's part of them and the progress total. (internal)
#include <ccm/core/scene.hpp>
#include <ccm/core/warnings.hpp>
#include <ccm/reports/matrix_run.hpp>
#include <set>
#include <string>
#include <vector>

namespace ccm::reports::detail {

struct PlannedScene {
  const SceneSpec* spec = nullptr;
  Scene scene;
  WarningLog import_warnings;
  std::vector<std::string> animations;  // the names the run computes, in order
};

struct MatrixPlan {
  std::vector<std::string> methods;       // in report order
  std::vector<const SceneSpec*> specs;    // every selected scene
  std::vector<PlannedScene> scenes;       // those that could be built
  std::vector<FailedSceneRecord> failed;  // those of a library that could not
  std::vector<WorkUnit> units;            // report order: scene, animation, method
  std::set<std::string> selected;         // keys of the units this run computes
  std::size_t total_steps = 0;            // the progress total of those units

  bool is_selected(const std::string& scene, const std::string& method,
                   const std::string& animation) const {
    return selected.count(scene + "/" + method + "/" + animation) > 0;
  }
  // The methods of `scene` the run computes (all of them, unless it is a shard); with
  // `animation`, those of that animation.
  std::vector<std::string> methods_of(const std::string& scene) const;
  std::vector<std::string> methods_of(const std::string& scene, const std::string& animation) const;
};

// Builds the selected scenes and lists the units, every one selected. A library's rig that
// cannot be read is a failed scene (`failed`) and the others run; a scene named on its own
// fails the plan instead (the scenario is wrong). Throws UsageError for a bad restriction and
// InputError for a bad scene or animation.
MatrixPlan plan_matrix(const Scenario& scenario, const RunOptions& options);

// For a shard run (options.shard): deals the units to the shards, fills the shard manifest
// (which options must have: a caller contract, else LogicError) and marks `report` as a shard;
// then keeps the shard's units only. Counts the progress total of the units the run computes.
void select_units(MatrixPlan& plan, const Scenario& scenario, const RunOptions& options,
                  Report& report);

}  // namespace ccm::reports::detail
