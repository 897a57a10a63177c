// The commands on report folders and rig files: `compare` (a report against a baseline),
// `merge` (shard folders into one report) and `export-rig` (a scene as a rig file).
#include <fmt/format.h>

#include <ccm/io/rig_export.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/report_comparison.hpp>
#include <ccm/reports/report_files.hpp>
#include <ccm/reports/report_folder.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/reports/report_merge.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <ccm/util/atomic_file.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.hpp"

namespace ccm::reports::detail {

namespace fs = std::filesystem;
using nlohmann::json;

int command_compare(const CompareArguments& args, const GlobalOptions& global, std::ostream& out) {
  const std::string& baseline_dir = args.baseline_dir;
  const std::string& current_dir = args.current_dir;
  const std::string& tolerances_file = args.tolerances_file;
  const Report baseline = read_report_folder(baseline_dir);
  const Report current = read_report_folder(current_dir);
  Tolerances tolerances = default_scenario().tolerances;
  if (!tolerances_file.empty()) {
    const Tolerances from_file = load_tolerances(tolerances_file);
    for (const auto& [metric, tolerance] : from_file.metrics)
      tolerances.metrics[metric] = tolerance;
    tolerances.images = from_file.images;
  } else if (!baseline.scenario_text.empty()) {
    // The tolerances the baseline was accepted with.
    try {
      const Scenario accepted =
          parse_scenario(baseline.scenario_text, baseline_dir + "/report.json:scenario.text");
      for (const auto& [metric, tolerance] : accepted.tolerances.metrics)
        tolerances.metrics[metric] = tolerance;
      if (accepted.tolerances.metrics.size()) tolerances.images = accepted.tolerances.images;
    } catch (const ScenarioError&) {
      // A baseline made by an older suite may hold a scenario this one rejects: defaults.
    }
  }
  std::error_code ec;
  fs::remove_all(fs::path(current_dir) / "compare", ec);  // no stale diff images
  const ComparisonResult result =
      compare_reports(baseline, baseline_dir, current, current_dir, tolerances);
  const std::string result_json = comparison_to_json_text(result);
  write_text_atomically(fs::path(current_dir) / "compare.json", result_json, Overwrite::kYes);
  write_report_files(current, current_dir, &result);
  if (global.json_output) {
    out << result_json;
  } else if (!global.quiet) {
    for (const PresenceChange& p : result.presence)
      out << fmt::format("{} {}: {}\n", p.missing ? "MISSING" : "new", p.what, p.item);
    for (const FailedFrameChange& f : result.failed_frames)
      out << fmt::format("{} {} frame {} ({:g} deg) at the {} stage: {}\n",
                         f.regression()        ? "REGRESSION failed frame"
                         : f.failed_in_current ? "still failing (failed in the baseline too):"
                                               : "recovered (failed in the baseline):",
                         f.run, f.frame, f.angle_deg, f.stage, f.error);
    for (const MetricChange& m : result.metric_changes) {
      auto text = [](const std::optional<double>& v) {
        return v ? fmt::format("{:.6g}", *v) : std::string("null");
      };
      out << fmt::format("{} {} frame {} ({:g} deg) {}: {} -> {} (allowed {:.3g})\n",
                         m.verdict == Verdict::kRegression ? "REGRESSION" : to_string(m.verdict),
                         m.run, m.frame, m.angle_deg, m.metric, text(m.baseline), text(m.current),
                         m.allowed);
    }
    for (const ImageChange& i : result.images)
      out << fmt::format("{} image {} frame {} {}: {}\n", i.passed ? "changed" : "REGRESSION",
                         i.run, i.frame, i.current_path, i.summary);
    for (const VerdictChange& v : result.verdicts)
      out << fmt::format("{} verdict {}: {} -> {}: {}\n", v.regression() ? "REGRESSION" : "changed",
                         v.item, v.baseline ? to_string(*v.baseline) : "new", to_string(v.current),
                         v.message);
    out << fmt::format(
        "ccm-suite compare: {} ({} metric values, {} images compared; see {}/compare.json)\n",
        result.regressed() ? fmt::format("{} regressions", result.regression_count())
                           : std::string("no regression"),
        result.metrics_compared, result.images_compared, current_dir);
  }
  return result.regressed() ? 1 : 0;
}

// A scene of the scenario as a rig file (glTF, Collada, FBX) with its skinning and animations:
// to try the generated limbs in other tools, or to make a rig library for tests.
int command_export_rig(const ExportRigArguments& args, const GlobalOptions& global,
                       std::ostream& out) {
  const std::string& scenario_file = args.scenario_file;
  const std::string& scene_name = args.scene;
  const std::string& out_file = args.out;
  const bool force = args.force;
  const Scenario scenario = scenario_for(scenario_file, "");
  const SceneSpec* spec = &scenario.scenes.front();
  if (!scene_name.empty()) {
    spec = nullptr;
    for (const SceneSpec& s : scenario.scenes)
      if (s.name == scene_name) spec = &s;
    if (!spec)
      throw UsageError(
          fmt::format("--scene: no scene named '{}' in {}", scene_name, scenario.source));
  }
  export_rig_scene(out_file, build_scene(*spec), overwrite_if(force), spec->rig_frame_rate);
  if (!global.quiet)
    out << fmt::format("ccm-suite export-rig: scene {} written to {}\n", spec->name, out_file);
  return kExitSuccess;
}

int command_merge(const MergeArguments& args, const GlobalOptions& global, std::ostream& out,
                  std::ostream& err) {
  // SIGINT/SIGTERM only set a flag: the staging folder is removed, the target untouched.
  const InterruptHandlers interrupt_handlers;
  ReportFolder folder(args.out, args.force);  // refuses an existing folder before any work
  MergeOptions options;
  for (const std::string& part : args.parts) options.parts.emplace_back(part);
  options.allow_missing = args.allow_missing;
  MergeResult merged;
  try {
    merged = merge_shard_reports(options, folder.staging());
    write_report_files(merged.report, folder.staging());
    throw_if_interrupted();
    folder.commit();
  } catch (const Interrupted&) {
    folder.discard();
    throw;
  }
  const Report& report = merged.report;
  const bool incomplete = report.status == "incomplete";
  if (global.json_output) {
    out << json{{"status", report.status},    {"report", folder.target().string()},
                {"runs", report.runs.size()}, {"missing_units", report.missing_units},
                {"notes", merged.notes},      {"frames_failed", report.failed_frame_count()}}
               .dump(1)
        << "\n";
  } else if (!global.quiet) {
    out << fmt::format("ccm-suite merge: report written to {} ({} runs, {} frames failed)\n",
                       folder.target().string(), report.runs.size(), report.failed_frame_count());
  }
  if (incomplete) {
    err << fmt::format("ccm-suite merge: INCOMPLETE: {} units missing:",
                       report.missing_units.size());
    for (const std::string& unit : report.missing_units) err << " " << unit;
    err << "\n";
    for (const std::string& note : merged.notes) err << "ccm-suite merge:   " << note << "\n";
    return kExitIncomplete;
  }
  return report.failed_frame_count() || !report.failed_scenes.empty() ? kExitFramesFailed
                                                                      : kExitSuccess;
}

}  // namespace ccm::reports::detail
