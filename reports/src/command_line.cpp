#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <CLI/CLI.hpp>
#include <ccm/kernel/atomic_file.hpp>
#include <ccm/kernel/mesh_io.hpp>
#include <ccm/kernel/rig_export.hpp>
#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/image_io.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <ccm/reports/bench_results.hpp>
#include <ccm/reports/command_line.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/machine_info.hpp>
#include <ccm/reports/matrix_run.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/metric_plots.hpp>
#include <ccm/reports/paper_claims.hpp>
#include <ccm/reports/quality_checks.hpp>
#include <ccm/reports/report_comparison.hpp>
#include <ccm/reports/report_files.hpp>
#include <ccm/reports/report_folder.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/reports/report_merge.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <ccm/reports/shard_manifest.hpp>
#include <ccm/reports/shard_plan.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <ccm/validators/reference_cache.hpp>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "reference_provider.hpp"

namespace ccm::reports {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct GlobalOptions {
  bool quiet = false;
  bool json_output = false;
  int threads = 0;  // 0: every core
};

struct RunArguments {
  std::string scenario_file;
  std::string rig_file;
  std::string out = "out/report";
  std::vector<std::string> methods;
  std::vector<std::string> scenes;
  std::string bench_file;
  bool force = false;
  bool print_default = false;
  bool no_images = false;
  bool fail_on_checks = false;
  std::string cache_dir;
  bool no_cache = false;
  std::string shard;  // "K/N": only that part of the matrix (shard_plan.hpp)
};

struct PlanArguments {
  std::string scenario_file;
  std::string rig_file;
  std::vector<std::string> methods;
  std::vector<std::string> scenes;
  int shards = 1;
  bool sbatch_hints = false;
};

struct MergeArguments {
  std::vector<std::string> parts;
  std::string out;
  bool force = false;
  bool allow_missing = false;
};

struct SingleJobArguments {
  std::string scenario_file;
  std::string rig_file;
  std::string scene;
  std::string method = "ccm";
  std::string animation;
  std::optional<int> frame;
  std::optional<double> angle;
  std::string out;
  std::string view = "side";
  int size = 512;
  bool force = false;
};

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
    if (scenario_file.empty()) scenario.methods = {"lbs", "dqs", "psd", "ccm"};
    scenario.source += fmt::format(" with --rig {}", rig_file);
  }
  return scenario;
}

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

int command_compare(const std::string& baseline_dir, const std::string& current_dir,
                    const std::string& tolerances_file, const GlobalOptions& global,
                    std::ostream& out) {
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

// A scene of the scenario as a rig file (glTF, Collada, FBX) with its skinning and animations:
// to try the generated limbs in other tools, or to make a rig library for tests.
int command_export_rig(const std::string& scenario_file, const std::string& scene_name,
                       const std::string& out_file, bool force, const GlobalOptions& global,
                       std::ostream& out) {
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
  export_rig_scene(out_file, build_scene(*spec), spec->rig_frame_rate, force);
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

// `--method reference`: the reference shape instead of a deformer's (deform, render,
// validate), e.g. to look at the elastic reference's elbow.
constexpr const char* kReferenceMethod = "reference";

// One scene, method and frame: the deform / render / validate commands.
struct SingleJob {
  Scenario scenario;
  Scene scene;
  const Animation* animation = nullptr;
  std::size_t frame = 0;
  MethodInstance method;
  std::vector<Vec3> positions;
  validators::ReferenceCache cache{validators::ReferenceCache::default_folder()};
  std::unique_ptr<detail::ReferenceProvider> reference;
};

std::unique_ptr<SingleJob> prepare_single_job(const SingleJobArguments& args) {
  auto job = std::make_unique<SingleJob>();
  job->scenario = scenario_for(args.scenario_file, args.rig_file);
  const SceneSpec* spec = &job->scenario.scenes.front();
  if (!args.scene.empty()) {
    spec = nullptr;
    for (const SceneSpec& s : job->scenario.scenes)
      if (s.name == args.scene) spec = &s;
    if (!spec)
      throw UsageError(
          fmt::format("--scene: no scene named '{}' in {}", args.scene, job->scenario.source));
  }
  job->scene = build_scene(*spec);
  const std::string animation = !args.animation.empty() ? args.animation
                                : spec->kind == SceneKind::kRig || spec->animations.empty()
                                    ? job->scene.animations.front().name
                                    : spec->animations.front();
  job->animation = job->scene.find_animation(animation);
  if (!job->animation)
    throw UsageError(
        fmt::format("--animation: scene '{}' has no animation '{}'", job->scene.name, animation));
  const auto& frames = job->animation->frames;
  if (args.frame) {
    if (*args.frame < 0 || static_cast<std::size_t>(*args.frame) >= frames.size())
      throw UsageError(fmt::format("--frame: {} is outside 0..{} of {}/{}", *args.frame,
                                   frames.size() - 1, job->scene.name, animation));
    job->frame = static_cast<std::size_t>(*args.frame);
  } else if (args.angle) {
    bool found = false;
    for (std::size_t f = 0; f < frames.size() && !found; ++f)
      if (std::abs(frames[f].angle_deg - *args.angle) < 1e-6) {
        job->frame = f;
        found = true;
      }
    if (!found)
      throw UsageError(fmt::format("--angle: {:g} is not a frame of {}/{} ({:g}..{:g})",
                                   *args.angle, job->scene.name, animation,
                                   frames.front().angle_deg, frames.back().angle_deg));
  } else {
    job->frame = frames.size() - 1;
  }
  ReferenceShapeFunction reference;
  job->reference =
      std::make_unique<detail::ReferenceProvider>(job->scene, job->scenario, job->cache);
  if (args.method == kReferenceMethod) {
    // The reference shape itself: the animation up to this frame (the elastic reference
    // warm-starts from the frames before it).
    Animation prefix = *job->animation;
    prefix.frames.resize(job->frame + 1);
    detail::ReferenceFrame frame = std::move(job->reference->frames(prefix).back());
    if (frame.positions.empty())
      throw InputError(fmt::format("--method reference: scene '{}' has no reference: {}",
                                   job->scene.name, frame.reason));
    job->positions = std::move(frame.positions);
    return job;
  }
  reference = [&job](const Pose& pose) { return job->reference->shape(pose); };
  job->method = make_method(args.method, job->scene, job->scenario, reference);
  job->positions.resize(job->scene.rig.bind_mesh.vertex_count());
  job->method.deformer->deform(job->animation->frames[job->frame].pose, job->positions);
  return job;
}

int command_deform(const SingleJobArguments& args, const GlobalOptions& global, std::ostream& out) {
  const auto job = prepare_single_job(args);
  Mesh mesh = job->scene.rig.bind_mesh;
  mesh.positions = job->positions;
  write_mesh(args.out, mesh, args.force);
  if (!global.quiet)
    out << fmt::format("ccm-suite deform: {} {} {} frame {} ({:g} deg) written to {}\n",
                       job->scene.name, args.method, job->animation->name, job->frame,
                       job->animation->frames[job->frame].angle_deg, args.out);
  return 0;
}

int command_render(const SingleJobArguments& args, const GlobalOptions& global, std::ostream& out) {
  render::View view{};
  try {
    view = render::parse_view(args.view);  // before the scene is built: a typo costs nothing
  } catch (const std::invalid_argument& error) {
    throw UsageError(fmt::format("--view: {}", error.what()));
  }
  const auto job = prepare_single_job(args);
  if (!args.force && fs::exists(args.out))
    throw InputError(fmt::format("{}: already exists; pass --force to replace it", args.out));
  render::MeshRenderer renderer(job->scene.rig.bind_mesh, job->scene.name);
  renderer.update(job->positions);
  render::RenderOptions options;
  options.width = options.height = args.size;
  const render::Camera camera =
      render::frame_camera(view, renderer.bounds(), args.size, args.size, true);
  render::Overlay overlay;
  validators::FrameValidator validator(job->scene.rig);
  overlay.highlighted_faces =
      validator.measure(job->animation->frames[job->frame].pose, job->positions)
          .self_intersecting_faces;
  render::write_png(renderer.render(camera, options, overlay), args.out);
  if (!global.quiet)
    out << fmt::format("ccm-suite render: {} {} {} frame {} ({} view) written to {}\n",
                       job->scene.name, args.method, job->animation->name, job->frame, args.view,
                       args.out);
  return 0;
}

int command_validate(const SingleJobArguments& args, const GlobalOptions& global,
                     std::ostream& out) {
  const auto job = prepare_single_job(args);
  const Pose& pose = job->animation->frames[job->frame].pose;
  validators::FrameValidator validator(job->scene.rig);
  // The animation up to this frame: the elastic reference warm-starts from the frames before.
  Animation prefix = *job->animation;
  prefix.frames.resize(job->frame + 1);
  const std::vector<Vec3> reference = job->reference->frames(prefix).back().positions;
  const validators::FrameMetrics metrics = validator.measure(pose, job->positions, reference);
  auto put = [](json& j, const validators::Metric& m) { j = m.value ? json(*m.value) : json(); };
  json table;
  put(table["volume"], metrics.volume);
  put(table["volume_ratio"], metrics.volume_ratio);
  put(table["self_intersections"], metrics.self_intersections);
  put(table["rms_to_reference"], metrics.rms_to_reference);
  put(table["max_to_reference"], metrics.max_to_reference);
  put(table["hausdorff_to_reference"], metrics.hausdorff_to_reference);
  put(table["joint_min_distance_ratio"], metrics.joint_min_distance_ratio);
  put(table["max_dihedral_deg"], metrics.max_dihedral_deg);
  put(table["edge_strain_max"], metrics.edge_strain_max);
  put(table["edge_strain_rms"], metrics.edge_strain_rms);
  if (global.json_output) {
    out << json{{"scene", job->scene.name},
                {"method", args.method},
                {"animation", job->animation->name},
                {"frame", job->frame},
                {"angle_deg", job->animation->frames[job->frame].angle_deg},
                {"metrics", table}}
               .dump(1)
        << "\n";
  } else {
    out << fmt::format("{} {} {} frame {} ({:g} deg)\n", job->scene.name, args.method,
                       job->animation->name, job->frame,
                       job->animation->frames[job->frame].angle_deg);
    for (auto it = table.begin(); it != table.end(); ++it)
      out << fmt::format(
          "  {:<26} {}\n", it.key(),
          it->is_null() ? std::string("n/a") : fmt::format("{:.6g}", it->get<double>()));
  }
  return 0;
}

void add_single_job_options(CLI::App& command, SingleJobArguments& args, bool needs_out,
                            const std::string& out_help) {
  command.add_option("--scenario", args.scenario_file, "Scenario file (TOML) defining the scenes")
      ->check(CLI::ExistingFile);
  command.add_option("--rig", args.rig_file, "A skinned mesh file (glTF, FBX, Collada, ...)")
      ->check(CLI::ExistingFile);
  command.add_option("--scene", args.scene, "Scene name (default: the scenario's first)");
  std::vector<std::string> methods = known_methods();
  methods.push_back(kReferenceMethod);
  command
      .add_option("--method", args.method,
                  "A method of `ccm-suite run`, or \"reference\" for the scenario's "
                  "reference shape")
      ->capture_default_str()
      ->check(CLI::IsMember(methods));
  command.add_option("--animation", args.animation, "Animation (default: the scene's first)");
  auto* frame = command.add_option("--frame", args.frame, "Frame index (default: the last)");
  command.add_option("--angle", args.angle, "Frame by its angle in degrees")->excludes(frame);
  if (needs_out) command.add_option("--out,-o", args.out, out_help)->required();
  command.add_flag("--force", args.force, "Replace an existing output file");
}

}  // namespace

int run_command_line(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                     bool err_is_terminal) {
  return run_command_line(args, out, err, err_is_terminal, CommandLineHooks{});
}

int run_command_line(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                     bool err_is_terminal, const CommandLineHooks& hooks) {
  CLI::App app{
      "ccm-suite: validation and benchmarking of the Control Cluster Method and the "
      "skinning methods it is compared with (LBS, DQS, PSD)",
      "ccm-suite"};
  app.require_subcommand(1);
  app.fallthrough();
  GlobalOptions global;
  app.add_flag("--quiet,-q", global.quiet, "Print nothing but errors");
  app.add_flag("--json", global.json_output, "Machine-readable JSON on stdout");
  app.add_option("--threads,-j", global.threads, "Worker threads (default: every core)")
      ->check(CLI::Range(0, 4096));

  const std::string global_footer =
      "Global options (anywhere on the line): --quiet, --json, --threads N; see ccm-suite --help";
  RunArguments run_args;
  CLI::App* run = app.add_subcommand(
      "run", "Run a scenario's matrix (scenes x methods x frames) and write a report folder");
  run->add_option("--scenario", run_args.scenario_file,
                  "Scenario file (TOML); default: the built-in one (see --print-default)")
      ->check(CLI::ExistingFile);
  run->add_option("--rig", run_args.rig_file,
                  "Shortcut: all four methods on this skinned mesh file's rig, its first clip")
      ->check(CLI::ExistingFile);
  run->add_option("--out,-o", run_args.out, "Report folder to write")->capture_default_str();
  run->add_option("--methods", run_args.methods, "Only these methods (comma separated)")
      ->delimiter(',');
  run->add_option("--scenes", run_args.scenes, "Only these scenes (comma separated)")
      ->delimiter(',');
  run->add_option("--bench", run_args.bench_file,
                  "Google Benchmark JSON (bench/) to plot vertices/s against mesh size")
      ->check(CLI::ExistingFile);
  run->add_flag("--force", run_args.force, "Replace an existing report folder");
  run->add_flag("--no-images", run_args.no_images, "Skip rendering (metrics and plots only)");
  run->add_flag("--fail-on-checks", run_args.fail_on_checks,
                "Exit 8 when a check or claim has an unexpected result (a failure, or an "
                "expected failure that passed); without it a completed run exits 0");
  run->add_option("--cache-dir", run_args.cache_dir,
                  "Folder of the elastic reference's cached frames (default "
                  "$XDG_CACHE_HOME/ccm-suite/reference or ~/.cache/ccm-suite/reference)");
  run->add_flag("--no-cache", run_args.no_cache,
                "Solve every reference frame, neither reading nor writing the cache");
  run->add_flag("--print-default", run_args.print_default,
                "Print the built-in default scenario and exit");
  run->add_option("--shard", run_args.shard,
                  "K/N: run only shard K of N of the (scene, method, animation) units, dealt by "
                  "cost (vertices x frames), into a partial report folder for `merge`");

  run->footer(global_footer);
  std::string baseline_dir, current_dir, tolerances_file;
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Compare a report with a baseline: exit 0 no regression, 1 regression, 5 bad "
      "report folder; writes CURRENT/compare.json and a section of CURRENT/index.html");
  compare->add_option("BASELINE", baseline_dir, "Baseline report folder")->required();
  compare->add_option("CURRENT", current_dir, "Current report folder")->required();
  compare
      ->add_option("--tolerances", tolerances_file,
                   "TOML file with a [tolerances] table (default: the baseline's scenario)")
      ->check(CLI::ExistingFile);

  compare->footer(global_footer);
  std::string export_scenario, export_scene, export_out;
  bool export_force = false;
  CLI::App* export_rig = app.add_subcommand(
      "export-rig", "Write a scene as a rig file (.gltf, .glb, .dae, .fbx) with its animations");
  export_rig->add_option("--scenario", export_scenario, "Scenario file (default: built-in)")
      ->check(CLI::ExistingFile);
  export_rig->add_option("--scene", export_scene, "Scene name (default: the scenario's first)");
  export_rig->add_option("--out,-o", export_out, "Rig file to write")->required();
  export_rig->add_flag("--force", export_force, "Replace an existing file");
  export_rig->footer(global_footer);
  PlanArguments plan_args;
  CLI::App* plan = app.add_subcommand(
      "plan", "Print how `run --shard K/N` deals the units to N shards, with scheduler hints");
  plan->add_option("--scenario", plan_args.scenario_file, "Scenario file (TOML)")
      ->check(CLI::ExistingFile);
  plan->add_option("--rig", plan_args.rig_file, "As for run")->check(CLI::ExistingFile);
  plan->add_option("--methods", plan_args.methods, "As for run")->delimiter(',');
  plan->add_option("--scenes", plan_args.scenes, "As for run")->delimiter(',');
  plan->add_option("--shards", plan_args.shards, "N")->required()->check(CLI::Range(1, 100000));
  plan->add_flag("--sbatch-hints", plan_args.sbatch_hints,
                 "Print only the largest shard's hints as sbatch options (--mem, --time)");
  plan->footer(global_footer);
  MergeArguments merge_args;
  CLI::App* merge = app.add_subcommand(
      "merge",
      "Merge the shard folders of `run --shard K/N` into one report: exit 0, 6 failed frames, "
      "9 incomplete (shards missing: the report is marked and compare refuses it), 5 parts "
      "that do not belong together");
  merge->add_option("PART", merge_args.parts, "Shard report folders (each shard once)")->required();
  merge->add_option("--out,-o", merge_args.out, "Report folder to write")->required();
  merge->add_flag("--force", merge_args.force, "Replace an existing report folder");
  merge->add_flag("--allow-missing", merge_args.allow_missing,
                  "A PART that does not exist or failed is a missing shard (report marked "
                  "incomplete, exit 9) instead of an error");
  merge->footer(global_footer);
  CLI::App* baseline = app.add_subcommand("baseline", "Manage baselines");
  baseline->require_subcommand(1);
  std::string update_current, update_baseline_dir;
  CLI::App* update = baseline->add_subcommand(
      "update", "Accept CURRENT as the new baseline (copied atomically to BASELINE)");
  update->add_option("CURRENT", update_current, "Report folder to accept")->required();
  update->add_option("BASELINE", update_baseline_dir, "Baseline folder to replace")->required();

  SingleJobArguments deform_args, render_args, validate_args;
  CLI::App* deform = app.add_subcommand("deform", "Deform one frame and write the mesh");
  add_single_job_options(*deform, deform_args, true, "Mesh file to write (.ply, .obj, .off, .stl)");
  CLI::App* render = app.add_subcommand("render", "Render one deformed frame to a PNG");
  add_single_job_options(*render, render_args, true, "PNG file to write");
  render->add_option("--view", render_args.view, "side, front, top or three-quarter")
      ->capture_default_str();
  render->add_option("--size", render_args.size, "Image width and height")
      ->capture_default_str()
      ->check(CLI::Range(8, 8192));
  CLI::App* validate = app.add_subcommand("validate", "Measure one deformed frame");
  add_single_job_options(*validate, validate_args, false, "");
  for (CLI::App* single : {deform, render, validate}) single->footer(global_footer);

  std::vector<const char*> argv;
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& error) {
    // --help and --version are "errors" that exit 0; every real parse error is a usage error.
    return app.exit(error, out, err) == 0 ? kExitSuccess : kExitUsage;
  }

  std::unique_ptr<tbb::global_control> thread_limit;
  if (global.threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(global.threads));
  const std::string command = app.get_subcommands().front()->get_name();
  try {
    if (command == "run") return command_run(run_args, global, out, err, err_is_terminal, hooks);
    if (command == "export-rig")
      return command_export_rig(export_scenario, export_scene, export_out, export_force, global,
                                out);
    if (command == "plan") return command_plan(plan_args, global, out);
    if (command == "merge") return command_merge(merge_args, global, out, err);
    if (command == "compare")
      return command_compare(baseline_dir, current_dir, tolerances_file, global, out);
    if (command == "baseline") {
      // Interrupted, the staging copy is removed and the old baseline stays (see run).
      const InterruptHandlers interrupt_handlers;
      update_baseline(update_current, update_baseline_dir);
      if (!global.quiet)
        out << fmt::format("ccm-suite baseline update: {} is now the baseline in {}\n",
                           update_current, update_baseline_dir);
      return 0;
    }
    if (command == "deform") return command_deform(deform_args, global, out);
    if (command == "render") return command_render(render_args, global, out);
    if (command == "validate") return command_validate(validate_args, global, out);
  } catch (const Interrupted& interrupted) {
    err << fmt::format("ccm-suite {}: {}; nothing was changed\n", command, interrupted.what());
    return kExitInterrupted + interrupted.signal;
  } catch (const std::exception& error) {
    const int code = exit_code_for(error);
    err << fmt::format("ccm-suite {}: {}{}\n", command,
                       code == kExitInternal ? "internal error: " : "", error.what());
    return code;
  } catch (...) {
    err << fmt::format("ccm-suite {}: internal error: an unknown exception\n", command);
    return kExitInternal;
  }
  return kExitUsage;  // unreachable: CLI11 requires one of the subcommands above
}

}  // namespace ccm::reports
