// report.json in and out. Reading validates against the shipped schema first, so that every
// consumer (compare, baseline update, the HTML writer) can trust the structure.
#include <fmt/format.h>

#include <ccm/reports/report_json.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace ccm::reports {
namespace {

using nlohmann::json;

json metric_value(const std::optional<double>& value) {
  if (!value || !std::isfinite(*value)) return nullptr;
  return *value;
}

}  // namespace

std::string report_to_json_text(const Report& report) {
  json root;
  root["schema_version"] = report.schema_version;
  root["status"] = report.status;
  if (!report.error.empty()) root["error"] = report.error;
  if (!report.missing_units.empty()) root["missing_units"] = report.missing_units;
  if (!report.failed_scenes.empty()) {
    json failed = json::array();
    for (const FailedSceneRecord& scene : report.failed_scenes)
      failed.push_back({{"scene", scene.scene}, {"path", scene.path}, {"reason", scene.reason}});
    root["failed_scenes"] = failed;
  }
  if (report.shard)
    root["shard"] = {{"index", report.shard->index},
                     {"count", report.shard->count},
                     {"scenario_hash", report.shard->scenario_hash}};
  root["failed_frames"] = report.failed_frame_count();
  root["suite"] = {{"name", "ccm-suite"},
                   {"version", report.suite_version},
                   {"git_revision", report.git_revision}};
  root["created_utc"] = report.created_utc;
  root["scenario"] = {{"name", report.scenario_name},
                      {"source", report.scenario_source},
                      {"text", report.scenario_text}};
  root["machine"] = {{"cores", report.machine.cores},
                     {"threads", report.machine.threads},
                     {"compiler", report.machine.compiler},
                     {"os", report.machine.os},
                     {"libraries", report.machine.libraries}};
  root["timing_s"] = {{"deform", report.times.deform_s},
                      {"reference", report.times.reference_s},
                      {"validate", report.times.validate_s},
                      {"render", report.times.render_s},
                      {"write", report.times.write_s},
                      {"total", report.times.total_s},
                      {"reference_mesh", report.times.reference_mesh_s},
                      {"reference_solve", report.times.reference_solve_s}};
  root["reference_cache"] = {{"folder", report.reference_cache.folder},
                             {"hits", report.reference_cache.hits},
                             {"misses", report.reference_cache.misses}};
  json runs = json::array();
  for (const RunRecord& run : report.runs) {
    json frames = json::array();
    for (const FrameRecord& frame : run.frames) {
      json metrics = json::object();
      json reasons = frame.null_reasons;
      for (const auto& [name, value] : frame.metrics) {
        metrics[name] = metric_value(value);
        if (value && !std::isfinite(*value) && !reasons.contains(name))
          reasons[name] = "not a finite number";
      }
      json frame_json = {{"index", frame.index},
                         {"angle_deg", frame.angle_deg},
                         {"time_s", frame.time_s},
                         {"frame_ms", frame.frame_ms},
                         {"status", frame.failed() ? "failed" : "ok"},
                         {"metrics", metrics},
                         {"null_reasons", reasons.is_null() ? json::object() : reasons},
                         {"images", frame.images}};
      if (frame.failed())
        frame_json["error"] = {{"stage", frame.failed_stage}, {"message", frame.error}};
      frames.push_back(std::move(frame_json));
    }
    runs.push_back({{"scene", run.scene},
                    {"method", run.method},
                    {"animation", run.animation},
                    {"vertex_count", run.vertex_count},
                    {"triangle_count", run.triangle_count},
                    {"sample_vertices", run.sample_vertices ? json(*run.sample_vertices) : json()},
                    {"warnings", run.warnings.empty() ? json::object() : json(run.warnings)},
                    {"frames", frames}});
  }
  root["runs"] = runs;
  json sheets = json::array();
  for (const ContactSheetRecord& sheet : report.contact_sheets)
    sheets.push_back({{"scene", sheet.scene},
                      {"animation", sheet.animation},
                      {"view", sheet.view},
                      {"path", sheet.path}});
  root["contact_sheets"] = sheets;
  json viewers = json::array();
  for (const ViewerRecord& viewer : report.viewers)
    viewers.push_back(
        {{"scene", viewer.scene}, {"animation", viewer.animation}, {"path", viewer.path}});
  root["viewers"] = viewers;
  json checks = json::array();
  for (const CheckRecord& check : report.checks) {
    // "passed" and "skipped" stay for readers of the first form: passed is "no gate stops".
    json item{{"scene", check.scene},
              {"method", check.method},
              {"check", check.check},
              {"kind", to_string(check.kind)},
              {"outcome", to_string(check.outcome)},
              {"passed", !check.unexpected()},
              {"skipped", check.skipped()},
              {"message", check.message},
              {"range", check.range},
              {"margin", metric_value(check.margin)}};
    if (!check.statement.empty()) item["statement"] = check.statement;
    if (!check.expected_reason.empty()) item["expected_reason"] = check.expected_reason;
    checks.push_back(std::move(item));
  }
  root["checks"] = checks;
  root["plots"] = report.plots;
  if (!report.bench.empty()) {
    json points = json::array();
    for (const BenchPoint& point : report.bench)
      points.push_back({{"method", point.method},
                        {"vertices", point.vertices},
                        {"vertices_per_second", point.vertices_per_second}});
    root["bench"] = {{"plot", report.bench_plot}, {"points", points}};
  }
  root["warnings"] = report.warnings.empty() ? json::object() : json(report.warnings);
  return root.dump(1) + "\n";
}

namespace {

Report parse_report(std::string_view text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::exception& error) {  // parse errors, and numbers that overflow a double
    throw ReportError(fmt::format("{}: malformed JSON ({}); the file is truncated or corrupt",
                                  source, error.what()));
  }
  if (!root.is_object() || !root.contains("schema_version"))
    throw ReportError(fmt::format("{}: not a ccm-suite report (no schema_version)", source));
  if (root["schema_version"] != kReportSchemaVersion)
    throw ReportError(fmt::format("{}: schema_version {} is not the supported version {}", source,
                                  root["schema_version"].dump(), kReportSchemaVersion));
  const std::vector<std::string> problems = validate_against_report_schema(text);
  if (!problems.empty()) {
    std::string message = fmt::format("{}: does not match the report schema:", source);
    for (std::size_t i = 0; i < problems.size() && i < 10; ++i) message += "\n  " + problems[i];
    if (problems.size() > 10) message += fmt::format("\n  ... and {} more", problems.size() - 10);
    throw ReportError(message);
  }
  Report report;
  report.schema_version = root["schema_version"];
  report.status = root["status"];
  report.error = root.value("error", "");
  if (root.contains("missing_units"))
    report.missing_units = root["missing_units"].get<std::vector<std::string>>();
  if (root.contains("failed_scenes"))
    for (const json& scene : root["failed_scenes"])
      report.failed_scenes.push_back({scene["scene"], scene["path"], scene["reason"]});
  if (root.contains("shard")) {
    const json& shard = root["shard"];
    report.shard = ShardMark{shard["index"], shard["count"], shard["scenario_hash"]};
  }
  report.suite_version = root["suite"]["version"];
  report.git_revision = root["suite"]["git_revision"];
  report.created_utc = root["created_utc"];
  report.scenario_name = root["scenario"]["name"];
  report.scenario_source = root["scenario"]["source"];
  report.scenario_text = root["scenario"]["text"];
  const json& machine = root["machine"];
  report.machine.cores = machine["cores"];
  report.machine.threads = machine["threads"];
  report.machine.compiler = machine["compiler"];
  report.machine.os = machine["os"];
  report.machine.libraries = machine["libraries"].get<std::map<std::string, std::string>>();
  const json& times = root["timing_s"];
  report.times.deform_s = times["deform"];
  report.times.reference_s = times["reference"];
  report.times.validate_s = times["validate"];
  report.times.render_s = times["render"];
  report.times.write_s = times["write"];
  report.times.total_s = times["total"];
  // Reports written before the elastic reference have neither (read as 0 / empty).
  report.times.reference_mesh_s = times.value("reference_mesh", 0.0);
  report.times.reference_solve_s = times.value("reference_solve", 0.0);
  if (const auto cache = root.find("reference_cache"); cache != root.end()) {
    report.reference_cache.folder = cache->value("folder", std::string());
    report.reference_cache.hits = cache->value("hits", std::size_t{0});
    report.reference_cache.misses = cache->value("misses", std::size_t{0});
  }
  for (const json& run_json : root["runs"]) {
    RunRecord run;
    run.scene = run_json["scene"];
    run.method = run_json["method"];
    run.animation = run_json["animation"];
    run.vertex_count = run_json["vertex_count"];
    run.triangle_count = run_json["triangle_count"];
    if (!run_json["sample_vertices"].is_null()) run.sample_vertices = run_json["sample_vertices"];
    run.warnings = run_json["warnings"].get<std::map<std::string, std::size_t>>();
    for (const json& frame_json : run_json["frames"]) {
      FrameRecord frame;
      frame.index = frame_json["index"];
      frame.angle_deg = frame_json["angle_deg"];
      frame.time_s = frame_json["time_s"];
      frame.frame_ms = frame_json["frame_ms"];
      for (auto it = frame_json["metrics"].begin(); it != frame_json["metrics"].end(); ++it)
        frame.metrics[it.key()] =
            it->is_null() ? std::nullopt : std::optional<double>(it->get<double>());
      frame.null_reasons = frame_json["null_reasons"].get<std::map<std::string, std::string>>();
      frame.images = frame_json["images"].get<std::map<std::string, std::string>>();
      // Reports written before failed frames were recorded have no status: every frame ok.
      if (frame_json.value("status", "ok") == "failed") {
        if (!frame_json.contains("error"))
          throw ReportError(fmt::format("{}: run {} frame {} failed but names no error", source,
                                        run.key(), frame.index));
        frame.failed_stage = frame_json["error"]["stage"];
        frame.error = frame_json["error"]["message"];
      }
      run.frames.push_back(std::move(frame));
    }
    report.runs.push_back(std::move(run));
  }
  for (const json& sheet : root["contact_sheets"])
    report.contact_sheets.push_back(
        {sheet["scene"], sheet["animation"], sheet["view"], sheet["path"]});
  // Optional: reports written before the 3D viewer have none.
  if (root.contains("viewers"))
    for (const json& viewer : root["viewers"])
      report.viewers.push_back({viewer["scene"], viewer["animation"], viewer["path"]});
  for (const json& check : root["checks"]) {
    CheckRecord record;
    record.scene = check["scene"];
    record.method = check["method"];
    record.check = check["check"];
    record.message = check["message"];
    // A report of the first form has only passed / skipped.
    const bool skipped = check["skipped"];
    const bool passed = check["passed"];
    record.outcome = skipped  ? CheckOutcome::kSkipped
                     : passed ? CheckOutcome::kPass
                              : CheckOutcome::kFail;
    if (check.contains("outcome"))
      record.outcome =
          check_outcome_from_string(check["outcome"].get<std::string>()).value_or(record.outcome);
    if (check.contains("kind"))
      record.kind =
          check_kind_from_string(check["kind"].get<std::string>()).value_or(CheckKind::kAbsolute);
    if (check.contains("range")) record.range = check["range"];
    if (check.contains("margin") && !check["margin"].is_null()) record.margin = check["margin"];
    if (check.contains("statement")) record.statement = check["statement"];
    if (check.contains("expected_reason")) record.expected_reason = check["expected_reason"];
    report.checks.push_back(std::move(record));
  }
  report.plots = root["plots"].get<std::vector<std::string>>();
  if (root.contains("bench")) {
    report.bench_plot = root["bench"]["plot"];
    for (const json& point : root["bench"]["points"])
      report.bench.push_back({point["method"], point["vertices"], point["vertices_per_second"]});
  }
  report.warnings = root["warnings"].get<std::map<std::string, std::size_t>>();
  if (root.contains("failed_frames") && root["failed_frames"] != report.failed_frame_count())
    throw ReportError(fmt::format("{}: failed_frames is {} but {} frames are marked failed", source,
                                  root["failed_frames"].dump(), report.failed_frame_count()));
  return report;
}

}  // namespace

Report report_from_json_text(std::string_view text, const std::string& source) {
  try {
    return parse_report(text, source);
  } catch (const json::exception& error) {
    // What the schema check lets through but the reader cannot take (a value of the wrong
    // kind): the file is still bad, not the suite.
    throw ReportError(
        fmt::format("{}: not a usable report ({}); the file is corrupt", source, error.what()));
  }
}

Report read_report_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw ReportError(fmt::format("{}: not a report folder (no such directory)", folder.string()));
  const std::filesystem::path path = folder / "report.json";
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ReportError(fmt::format("{}: missing; {} is not a complete report folder", path.string(),
                                  folder.string()));
  std::ostringstream text;
  text << in.rdbuf();
  Report report = report_from_json_text(text.str(), path.string());
  if (report.status == "incomplete") {
    std::string missing;
    for (std::size_t i = 0; i < report.missing_units.size() && i < 10; ++i)
      missing += (i ? ", " : "") + report.missing_units[i];
    if (report.missing_units.size() > 10)
      missing += fmt::format(" and {} more", report.missing_units.size() - 10);
    throw ReportError(fmt::format(
        "{}: the report is INCOMPLETE: a merge of shards that lacks {} units ({}); it cannot "
        "be compared or become a baseline",
        path.string(), report.missing_units.size(), missing));
  }
  if (report.shard)
    throw ReportError(fmt::format(
        "{}: a partial report (shard {} of {}); merge the shards (ccm-suite merge) and compare "
        "the merged report",
        path.string(), report.shard->index, report.shard->count));
  if (report.status != "complete")
    throw ReportError(fmt::format("{}: the run failed ({}); it cannot be compared", path.string(),
                                  report.error.empty() ? "no reason" : report.error));
  return report;
}

}  // namespace ccm::reports
