#pragma once
// Runs a scenario's matrix: every scene x animation x method x frame is deformed, measured
// against the reference shape and rendered; the result is the Report that report.json holds.
#include <ccm/reports/frame_stage.hpp>
#include <ccm/reports/progress.hpp>
#include <ccm/reports/report.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm/reports/shard_manifest.hpp>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ccm::reports {

struct RunOptions {
  std::filesystem::path folder;      // images are written below this (the report folder)
  std::vector<std::string> methods;  // restrict to these (empty: the scenario's)
  std::vector<std::string> scenes;   // restrict to these scene names (empty: all)
  bool render = true;
  // The elastic reference's disk cache (ccm-suite run: --cache-dir, default
  // ReferenceCache::default_folder(); --no-cache). Empty: no cache, every run solves.
  std::filesystem::path reference_cache;
  FrameStageHook before_frame_stage;  // test seam for fault injection (empty: none)
  // Only shard K of N of the (scene, method, animation) units (shard_plan.hpp). The report
  // is then partial (Report::shard is set), has no contact sheets (they span methods), and
  // *shard_manifest (required: without it run_matrix throws LogicError) receives the plan, and what
  // `merge` needs to build the rest; the sheets' thumbnails are written below `folder`
  // (kShardThumbnailFolder).
  std::optional<ShardSpec> shard;
  ShardManifest* shard_manifest = nullptr;
};

// Throws InputError on a bad scene, method or restriction, before any frame is computed.
// A frame whose reference, deformation, validation or rendering throws becomes a failed
// frame of the report (its stage and message kept, its metrics null) and the matrix goes
// on; failures outside frames (building a scene, binding a method) propagate. Between
// frames and stages it checks for SIGINT/SIGTERM and throws Interrupted (interrupt.hpp).
// Timings of the deform, reference, validate, render and (image) write stages are filled in.
Report run_matrix(const Scenario& scenario, const RunOptions& options, Progress& progress);

// The matrix's units in report order (scene, animation, method), shards not yet assigned:
// builds every selected scene (a rig is imported) to learn its vertices and animations.
// Same errors as run_matrix before its first frame.
std::vector<WorkUnit> matrix_units(const Scenario& scenario, const RunOptions& options);

}  // namespace ccm::reports
