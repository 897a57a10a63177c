#pragma once
// shard.json, beside a shard's partial report.json: the whole plan (every unit and its
// shard), and what `merge` needs to rebuild what no single shard can write alone: the run's
// method rows and views (contact sheets span methods), each animation's column labels, and
// the run-wide warnings by where they came from, so that work two shards both did (building
// a scene, solving its reference) is counted once.
#include <ccm/reports/shard_plan.hpp>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::reports {

// Where a run-wide warning came from, per scene: "import", "bind" and "reference_build"
// (once per scene), "sample:<method>" (binding that method's samples) and
// "animation:<name>" (that animation's reference sequence).
using WarningSources =
    std::map<std::string, std::map<std::string, std::map<std::string, std::size_t>>>;

struct ShardManifest {
  int index = 1;
  int count = 1;
  std::string scenario_hash;
  std::string suite_version;
  std::string git_revision;
  bool render = true;
  std::vector<std::string> methods;  // the whole run's methods, in report order
  std::vector<std::string> views;
  std::vector<WorkUnit> units;  // the whole plan, in report order, each with its shard
  std::map<std::string, std::vector<std::string>> column_labels;  // "scene/animation"
  // Per frame, the caption of the sheets' reference row (for each animation the shard ran).
  std::map<std::string, std::vector<std::string>> reference_captions;
  WarningSources warning_sources;  // scene -> source -> report warning key -> count
};

inline constexpr const char* kShardManifestFile = "shard.json";
// Below a shard folder: the contact sheet thumbnails (thumbnail_file.hpp).
inline constexpr const char* kShardThumbnailFolder = "shard-thumbnails";

std::string shard_manifest_to_json_text(const ShardManifest& manifest);
// Throws ReportError naming `source` when the text is not a shard manifest.
ShardManifest shard_manifest_from_json_text(std::string_view text, const std::string& source);

}  // namespace ccm::reports
