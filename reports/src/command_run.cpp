// `ccm-suite run` and `ccm-suite plan`: a scenario's matrix, whole or one shard of it, and
// the deal of its shards.
#include <fmt/format.h>
#include <tbb/info.h>

#include <ccm/reports/bench_results.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/machine_info.hpp>
#include <ccm/reports/matrix_run.hpp>
#include <ccm/reports/method_table.hpp>
#include <ccm/reports/metric_plots.hpp>
#include <ccm/reports/paper_claims.hpp>
#include <ccm/reports/quality_checks.hpp>
#include <ccm/reports/report_files.hpp>
#include <ccm/reports/report_folder.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/reports/shard_manifest.hpp>
#include <ccm/reports/shard_plan.hpp>
#include <ccm/util/atomic_file.hpp>
#include <ccm/validators/reference_cache.hpp>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.hpp"

namespace ccm::reports::detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string timing_text(const StageTimes& t) {
  return fmt::format(
      "wall {:.2f} s = deform {:.2f} s + reference {:.2f} s + validate {:.2f} s + render {:.2f} s "
      "+ write {:.2f} s (+ {:.2f} s set-up)",
      t.total_s, t.deform_s, t.reference_s, t.validate_s, t.render_s, t.write_s,
      std::max(0.0,
               t.total_s - t.deform_s - t.reference_s - t.validate_s - t.render_s - t.write_s));
}

json timing_json(const StageTimes& t) {
  return {{"deform", t.deform_s}, {"reference", t.reference_s}, {"validate", t.validate_s},
          {"render", t.render_s}, {"write", t.write_s},         {"total", t.total_s}};
}

// The message and exit code (128 + signal) of a run stopped by SIGINT/SIGTERM; its staging
// folder is removed, so no report of it exists anywhere.
int interrupted_run(int signal_number, ReportFolder& folder, Progress& progress,
                    std::ostream& err) {
  progress.finish();
  folder.discard();
  err << fmt::format("ccm-suite run: {}; the partial output was removed and {} was not touched\n",
                     Interrupted(signal_number).what(), folder.target().string());
  return kExitInterrupted + signal_number;
}

}  // namespace

Scenario scenario_for(const std::string& scenario_file, const std::string& rig_file) {
  Scenario scenario = scenario_file.empty() ? default_scenario() : load_scenario(scenario_file);
  if (!rig_file.empty()) {
    // The newcomer's shortcut: every method on the file's rig, its first clip (or a bend
    // sweep of its joints when it has none), the default views and images.
    SceneSpec rig;
    rig.kind = SceneKind::kRig;
    rig.name = fs::path(rig_file).stem().string();
    rig.rig_path = rig_file;
    rig.bend = {0.0, 90.0, 10.0};
    scenario.scenes = {rig};
    // The default scenario's CCM ablations and variants are about the generated limbs'
    // layout; the shortcut runs the four methods.
    if (scenario_file.empty()) scenario.methods = base_method_names();
    scenario.source += fmt::format(" with --rig {}", rig_file);
  }
  return scenario;
}

int command_run(const RunArguments& args, const GlobalOptions& global, std::ostream& out,
                std::ostream& err, bool err_is_terminal, const CommandLineHooks& hooks) {
  if (args.print_default) {
    out << default_scenario_text();
    return 0;
  }
  // From here on SIGINT/SIGTERM only set a flag; the run checks it between frames and stages.
  const InterruptHandlers interrupt_handlers;
  const auto start = std::chrono::steady_clock::now();
  std::optional<ShardSpec> shard;
  if (!args.shard.empty()) {
    shard = parse_shard_spec(args.shard);
    if (!args.bench_file.empty())
      throw UsageError("--bench cannot be combined with --shard: give it to a single run");
  }
  const Scenario scenario = scenario_for(args.scenario_file, args.rig_file);
  std::vector<BenchPoint> bench;
  if (!args.bench_file.empty()) bench = read_deformer_throughput(args.bench_file);
  ReportFolder folder(args.out, args.force);  // refuses an existing folder before any work

  Progress progress(err, Progress::style_for(global.quiet || global.json_output, err_is_terminal));
  const int threads = global.threads > 0 ? global.threads : tbb::info::default_concurrency();
  Report report;
  report.suite_version = suite_version();
  report.git_revision = git_revision();
  report.created_utc = utc_timestamp();
  report.machine = describe_machine(threads);
  try {
    RunOptions options;
    options.folder = folder.staging();
    options.methods = args.methods;
    options.scenes = args.scenes;
    options.render = !args.no_images;
    if (!args.no_cache)
      options.reference_cache = args.cache_dir.empty()
                                    ? validators::ReferenceCache::default_folder()
                                    : std::filesystem::path(args.cache_dir);
    options.before_frame_stage = hooks.before_frame_stage;
    ShardManifest manifest;
    options.shard = shard;
    if (shard) options.shard_manifest = &manifest;
    Report run = run_matrix(scenario, options, progress);
    run.suite_version = report.suite_version;
    run.git_revision = report.git_revision;
    run.created_utc = report.created_utc;
    run.machine = report.machine;
    report = std::move(run);
    report.bench = bench;
    // A shard has some methods of some scenes: its checks, claims and plots would judge a
    // part as if it were the whole; `merge` makes them over every shard's runs.
    if (!shard) {
      // Claims first: the summary opens with them.
      report.checks = evaluate_claims(report, scenario.claims);
      for (CheckRecord& check : evaluate_checks(report, scenario.checks))
        report.checks.push_back(std::move(check));
    }
    const auto write_start = std::chrono::steady_clock::now();
    throw_if_interrupted();
    // Plots are still wanted without images; they need gnuplot either way.
    if (!shard) write_report_plots(report, folder.staging());
    throw_if_interrupted();
    const double plots_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - write_start).count();
    report.times.write_s += plots_s;
    report.times.total_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_report_files(report, folder.staging());
    if (shard) {
      manifest.suite_version = report.suite_version;
      manifest.git_revision = report.git_revision;
      write_text_atomically(folder.staging() / kShardManifestFile,
                            shard_manifest_to_json_text(manifest), Overwrite::kYes);
    }
    // The last check: once committed, the new report is complete and in place.
    throw_if_interrupted();
    folder.commit();
  } catch (const Interrupted& interrupted) {
    return interrupted_run(interrupted.signal, folder, progress, err);
  } catch (const std::exception& error) {
    // A signal also reaches child processes (gnuplot): what failed then is the interrupt.
    if (const int signal_number = pending_interrupt())
      return interrupted_run(signal_number, folder, progress, err);
    progress.finish();
    report.status = "failed";
    report.error = error.what();
    report.scenario_name = scenario.name;
    report.scenario_source = scenario.source;
    report.scenario_text = scenario.text;
    try {
      write_text_atomically(folder.staging() / "report.json", report_to_json_text(report),
                            Overwrite::kYes);
    } catch (...) {
    }
    const fs::path failed = folder.fail(error.what());
    err << fmt::format(
        "ccm-suite run: FAILED: {}\nccm-suite run: the incomplete output is in {} "
        "(marked FAILED); {} was not touched\n",
        error.what(), failed.string(), folder.target().string());
    return exit_code_for(error);
  }
  std::size_t frames = 0;
  const CheckTally tally = tally_checks(report.checks);
  for (const RunRecord& run : report.runs) frames += run.frames.size();
  const std::size_t failed_frames = report.failed_frame_count();
  // Failed frames go to stderr whatever the output mode: they decide the exit code.
  for (const RunRecord& run : report.runs)
    for (const FrameRecord& frame : run.frames)
      if (frame.failed())
        err << fmt::format(
            "ccm-suite run: FAILED frame {} frame {} ({:g} deg) at the {} stage: {}\n", run.key(),
            frame.index, frame.angle_deg, frame.failed_stage, frame.error);
  if (global.json_output) {
    out << json{{"status", "complete"},
                {"report", folder.target().string()},
                {"runs", report.runs.size()},
                {"frames", frames},
                {"frames_failed", failed_frames},
                {"checks", report.checks.size()},
                {"checks_failed", tally.unexpected()},
                {"check_outcomes",
                 {{"pass", tally.pass},
                  {"fail", tally.fail},
                  {"xfail", tally.xfail},
                  {"xpass", tally.xpass},
                  {"skip", tally.skipped}}},
                {"timing_s", timing_json(report.times)}}
               .dump(1)
        << "\n";
  } else if (!global.quiet) {
    if (shard)
      out << fmt::format(
          "ccm-suite run: shard {} of {} (scenario {}): {} units; merge every shard with "
          "`ccm-suite merge`\n",
          shard->index, shard->count, report.shard->scenario_hash, report.runs.size());
    out << fmt::format(
        "ccm-suite run: report written to {} ({} runs, {} frames, {} failed; {} checks: {} "
        "pass, {} fail, {} expected failures, {} unexpected passes, {} skipped)\n",
        folder.target().string(), report.runs.size(), frames, failed_frames, tally.total(),
        tally.pass, tally.fail, tally.xfail, tally.xpass, tally.skipped);
    out << "ccm-suite run: " << timing_text(report.times) << "\n";
    const ReferenceCacheRecord& cache = report.reference_cache;
    out << fmt::format(
        "ccm-suite run: reference {:.2f} s: mesh {:.2f} s, solve {:.2f} s; cache {}\n",
        report.times.reference_s, report.times.reference_mesh_s, report.times.reference_solve_s,
        cache.folder.empty()
            ? std::string("off")
            : fmt::format("{} ({} hits, {} misses)", cache.folder, cache.hits, cache.misses));
  }
  // Unexpected results are listed whatever the output mode when they decide the exit code.
  if (args.fail_on_checks)
    for (const CheckRecord& check : report.checks)
      if (check.unexpected())
        err << fmt::format(
            "ccm-suite run: {} {} {}/{} ({}): {}\n",
            check.outcome == CheckOutcome::kUnexpectedPass ? "UNEXPECTED PASS" : "FAILED",
            to_string(check.kind), check.scene, check.method, check.check, check.message);
  for (const FailedSceneRecord& scene : report.failed_scenes)
    err << fmt::format("ccm-suite run: FAILED scene {} ({}): {}\n", scene.scene, scene.path,
                       scene.reason);
  if (failed_frames || !report.failed_scenes.empty()) return kExitFramesFailed;
  if (args.fail_on_checks && tally.unexpected()) return kExitChecksFailed;
  return kExitSuccess;
}

// The deal of `run --shard K/N` without running it, and the scheduler hints of its shards.
int command_plan(const PlanArguments& args, const GlobalOptions& global, std::ostream& out) {
  const Scenario scenario = scenario_for(args.scenario_file, args.rig_file);
  RunOptions options;
  options.methods = args.methods;
  options.scenes = args.scenes;
  std::vector<WorkUnit> units = matrix_units(scenario, options);
  assign_shards(units, args.shards);
  std::vector<ShardResources> shards;
  ShardResources largest;
  for (int k = 1; k <= args.shards; ++k) {
    shards.push_back(estimate_shard_resources(units, k));
    largest.memory_mib = std::max(largest.memory_mib, shards.back().memory_mib);
    largest.time_minutes = std::max(largest.time_minutes, shards.back().time_minutes);
  }
  if (args.sbatch_hints) {
    // One line for sbatch: every task of an array job gets the same resources.
    out << fmt::format("--mem={:.0f}M --time={:.0f}\n", largest.memory_mib, largest.time_minutes);
    return kExitSuccess;
  }
  if (global.json_output) {
    json shard_json = json::array();
    for (std::size_t k = 0; k < shards.size(); ++k)
      shard_json.push_back({{"index", k + 1},
                            {"units", shards[k].units},
                            {"cost", shards[k].cost},
                            {"memory_mib", shards[k].memory_mib},
                            {"time_minutes", shards[k].time_minutes}});
    json unit_json = json::array();
    for (const WorkUnit& unit : units)
      unit_json.push_back({{"unit", unit.key()},
                           {"vertices", unit.vertices},
                           {"frames", unit.frames},
                           {"cost", unit.cost()},
                           {"shard", unit.shard}});
    out << json{{"shards", shard_json}, {"units", unit_json}}.dump(1) << "\n";
    return kExitSuccess;
  }
  for (std::size_t k = 0; k < shards.size(); ++k) {
    out << fmt::format(
        "shard {}/{}: {} units, cost {:.0f} vertex-frames, hints {:.0f} MiB, {:.0f} min\n", k + 1,
        shards.size(), shards[k].units, shards[k].cost, shards[k].memory_mib,
        shards[k].time_minutes);
    for (const WorkUnit& unit : units)
      if (unit.shard == static_cast<int>(k) + 1)
        out << fmt::format("  {} ({} vertices x {} frames)\n", unit.key(), unit.vertices,
                           unit.frames);
  }
  return kExitSuccess;
}

}  // namespace ccm::reports::detail
