#pragma once
// `ccm-suite merge`: the partial reports of `run --shard K/N` into one report folder that is
// the report a single run of the same scenario writes (timings aside): runs in report
// order, images copied, contact sheets built from the shards' exact thumbnails, plots drawn
// and checks and claims evaluated again over the merged runs (a claim compares methods that
// different shards ran, so the shards' own verdicts would be wrong).
#include <ccm/reports/report.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace ccm::reports {

struct MergeOptions {
  std::vector<std::filesystem::path> parts;
  // A part folder that does not exist, or holds a failed run, counts as a missing shard
  // instead of an error (the scheduler's "merge what finished" path).
  bool allow_missing = false;
};

struct MergeResult {
  Report report;                   // status "incomplete" with missing_units when shards are missing
  std::vector<std::string> notes;  // why each missing shard is missing, for the user
};

// Writes the merged report's images and plots below `folder` (a staging folder) and returns
// the report, whose documents the caller writes. Throws ReportError naming the part when a
// part is not a shard report, when parts come from different scenarios, plans or suite
// revisions, or when a shard is given twice; InputError when a file cannot be copied.
MergeResult merge_shard_reports(const MergeOptions& options, const std::filesystem::path& folder);

}  // namespace ccm::reports
