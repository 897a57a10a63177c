// The ccm-suite command line: every command's options (CLI11), the dispatch to the command's
// own file (commands.hpp), and the one place an escaping exception becomes a message and an
// exit code.
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <ccm/reports/command_line.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/report_files.hpp>
#include <memory>

#include "commands.hpp"

namespace ccm::reports {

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
  detail::GlobalOptions global;
  app.add_flag("--quiet,-q", global.quiet, "Print nothing but errors");
  app.add_flag("--json", global.json_output, "Machine-readable JSON on stdout");
  app.add_option("--threads,-j", global.threads, "Worker threads (default: every core)")
      ->check(CLI::Range(0, 4096));

  const std::string global_footer =
      "Global options (anywhere on the line): --quiet, --json, --threads N; see ccm-suite --help";
  detail::RunArguments run_args;
  CLI::App* run = app.add_subcommand(
      "run", "Run a scenario's matrix (scenes x methods x frames) and write a report folder");
  run->add_option("--scenario", run_args.scenario_file,
                  "Scenario file (TOML); default: the built-in one (see --print-default)")
      ->check(CLI::ExistingFile);
  run->add_option("--rig", run_args.rig_file,
                  "Shortcut: every base method (lbs, dqs, psd, ccm, cor, ddm) on this skinned mesh "
                  "file's rig, its first clip")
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
  detail::CompareArguments compare_args;
  CLI::App* compare = app.add_subcommand(
      "compare",
      "Compare a report with a baseline: exit 0 no regression, 1 regression, 5 bad "
      "report folder; writes CURRENT/compare.json and a section of CURRENT/index.html");
  compare->add_option("BASELINE", compare_args.baseline_dir, "Baseline report folder")->required();
  compare->add_option("CURRENT", compare_args.current_dir, "Current report folder")->required();
  compare
      ->add_option("--tolerances", compare_args.tolerances_file,
                   "TOML file with a [tolerances] table (default: the baseline's scenario)")
      ->check(CLI::ExistingFile);

  compare->footer(global_footer);
  detail::ExportRigArguments export_args;
  CLI::App* export_rig = app.add_subcommand(
      "export-rig", "Write a scene as a rig file (.gltf, .glb, .dae, .fbx) with its animations");
  export_rig
      ->add_option("--scenario", export_args.scenario_file, "Scenario file (default: built-in)")
      ->check(CLI::ExistingFile);
  export_rig->add_option("--scene", export_args.scene,
                         "Scene name (default: the scenario's first)");
  export_rig->add_option("--out,-o", export_args.out, "Rig file to write")->required();
  export_rig->add_flag("--force", export_args.force, "Replace an existing file");
  export_rig->footer(global_footer);
  detail::PlanArguments plan_args;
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
  detail::MergeArguments merge_args;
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

  detail::SingleJobArguments deform_args, render_args, validate_args;
  CLI::App* deform = app.add_subcommand("deform", "Deform one frame and write the mesh");
  detail::add_single_job_options(*deform, deform_args, true,
                                 "Mesh file to write (.ply, .obj, .off, .stl)");
  CLI::App* render = app.add_subcommand("render", "Render one deformed frame to a PNG");
  detail::add_single_job_options(*render, render_args, true, "PNG file to write");
  render->add_option("--view", render_args.view, "side, front, top or three-quarter")
      ->capture_default_str();
  render->add_option("--size", render_args.size, "Image width and height")
      ->capture_default_str()
      ->check(CLI::Range(8, 8192));
  CLI::App* validate = app.add_subcommand("validate", "Measure one deformed frame");
  detail::add_single_job_options(*validate, validate_args, false, "");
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
    if (command == "run")
      return detail::command_run(run_args, global, out, err, err_is_terminal, hooks);
    if (command == "export-rig") return detail::command_export_rig(export_args, global, out);
    if (command == "plan") return detail::command_plan(plan_args, global, out);
    if (command == "merge") return detail::command_merge(merge_args, global, out, err);
    if (command == "compare") return detail::command_compare(compare_args, global, out);
    if (command == "baseline") {
      // Interrupted, the staging copy is removed and the old baseline stays (see run).
      const InterruptHandlers interrupt_handlers;
      update_baseline(update_current, update_baseline_dir);
      if (!global.quiet)
        out << fmt::format("ccm-suite baseline update: {} is now the baseline in {}\n",
                           update_current, update_baseline_dir);
      return 0;
    }
    if (command == "deform") return detail::command_deform(deform_args, global, out);
    if (command == "render") return detail::command_render(render_args, global, out);
    if (command == "validate") return detail::command_validate(validate_args, global, out);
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
