#pragma once
// Runs a scenario's matrix: every scene x animation x method x frame is deformed, measured
// against the reference shape and rendered; the result is the Report that report.json holds.
#include <ccm/reports/progress.hpp>
#include <ccm/reports/report.hpp>
#include <ccm/reports/scenario.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace ccm::reports {

struct RunOptions {
  std::filesystem::path folder;      // images are written below this (the report folder)
  std::vector<std::string> methods;  // restrict to these (empty: the scenario's)
  std::vector<std::string> scenes;   // restrict to these scene names (empty: all)
  bool render = true;
};

// Throws InputError on a bad scene, method or restriction; other failures propagate.
// Timings of the deform, reference, validate, render and (image) write stages are filled in.
Report run_matrix(const Scenario& scenario, const RunOptions& options, Progress& progress);

}  // namespace ccm::reports
