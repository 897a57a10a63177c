// shard.json in and out.
#include <fmt/format.h>

#include <ccm/reports/report_json.hpp>
#include <ccm/reports/shard_manifest.hpp>
#include <nlohmann/json.hpp>

namespace ccm::reports {

using nlohmann::json;

std::string shard_manifest_to_json_text(const ShardManifest& manifest) {
  json units = json::array();
  for (const WorkUnit& unit : manifest.units)
    units.push_back({{"scene", unit.scene},
                     {"method", unit.method},
                     {"animation", unit.animation},
                     {"vertices", unit.vertices},
                     {"frames", unit.frames},
                     {"shard", unit.shard}});
  json root = {{"format", "ccm-suite shard"},
               {"index", manifest.index},
               {"count", manifest.count},
               {"scenario_hash", manifest.scenario_hash},
               {"suite_version", manifest.suite_version},
               {"git_revision", manifest.git_revision},
               {"render", manifest.render},
               {"methods", manifest.methods},
               {"views", manifest.views},
               {"units", units},
               {"column_labels", manifest.column_labels},
               {"reference_captions", manifest.reference_captions},
               {"warning_sources", manifest.warning_sources}};
  return root.dump(1) + "\n";
}

ShardManifest shard_manifest_from_json_text(std::string_view text, const std::string& source) {
  try {
    const json root = json::parse(text);
    if (!root.is_object() || root.value("format", "") != "ccm-suite shard")
      throw ReportError(fmt::format("{}: not a ccm-suite shard manifest", source));
    ShardManifest manifest;
    manifest.index = root.at("index");
    manifest.count = root.at("count");
    manifest.scenario_hash = root.at("scenario_hash");
    manifest.suite_version = root.at("suite_version");
    manifest.git_revision = root.at("git_revision");
    manifest.render = root.at("render");
    manifest.methods = root.at("methods").get<std::vector<std::string>>();
    manifest.views = root.at("views").get<std::vector<std::string>>();
    for (const json& unit : root.at("units"))
      manifest.units.push_back({unit.at("scene"), unit.at("method"), unit.at("animation"),
                                unit.at("vertices"), unit.at("frames"), unit.at("shard")});
    manifest.column_labels =
        root.at("column_labels").get<std::map<std::string, std::vector<std::string>>>();
    manifest.reference_captions =
        root.at("reference_captions").get<std::map<std::string, std::vector<std::string>>>();
    manifest.warning_sources = root.at("warning_sources").get<WarningSources>();
    return manifest;
  } catch (const json::exception& error) {
    throw ReportError(fmt::format("{}: not a usable shard manifest ({})", source, error.what()));
  }
}

}  // namespace ccm::reports
