#pragma once
// The commands of ccm-suite, one file each (internal): command_run.cpp (run, plan),
// command_report_folders.cpp (compare, merge, export-rig), command_single_job.cpp (deform,
// render, validate). command_line.cpp declares their options (CLI11) and dispatches.
#include <CLI/CLI.hpp>
#include <ccm/reports/command_line.hpp>
#include <ccm/reports/scenario.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace ccm::reports::detail {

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

struct CompareArguments {
  std::string baseline_dir;
  std::string current_dir;
  std::string tolerances_file;
};

struct ExportRigArguments {
  std::string scenario_file;
  std::string scene;
  std::string out;
  bool force = false;
};

// The scenario a command runs: the file, or the built-in one; `--rig` replaces its scenes by
// the rig file's.
Scenario scenario_for(const std::string& scenario_file, const std::string& rig_file);

int command_run(const RunArguments& args, const GlobalOptions& global, std::ostream& out,
                std::ostream& err, bool err_is_terminal, const CommandLineHooks& hooks);
int command_plan(const PlanArguments& args, const GlobalOptions& global, std::ostream& out);
int command_compare(const CompareArguments& args, const GlobalOptions& global, std::ostream& out);
int command_merge(const MergeArguments& args, const GlobalOptions& global, std::ostream& out,
                  std::ostream& err);
int command_export_rig(const ExportRigArguments& args, const GlobalOptions& global,
                       std::ostream& out);
int command_deform(const SingleJobArguments& args, const GlobalOptions& global, std::ostream& out);
int command_render(const SingleJobArguments& args, const GlobalOptions& global, std::ostream& out);
int command_validate(const SingleJobArguments& args, const GlobalOptions& global,
                     std::ostream& out);
// --scenario, --rig, --scene, --method, --animation, --frame/--angle, --out and --force of
// deform, render and validate.
void add_single_job_options(CLI::App& command, SingleJobArguments& args, bool needs_out,
                            const std::string& out_help);

}  // namespace ccm::reports::detail
