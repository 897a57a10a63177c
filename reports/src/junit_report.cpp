#include <fmt/format.h>

#include <ccm/reports/junit_report.hpp>
#include <ccm/reports/markup_escape.hpp>
#include <map>
#include <vector>

namespace ccm::reports {
namespace {

std::string xml_escape(const std::string& text) {
  return markup_escape(text);
}

}  // namespace

std::string render_junit_xml(const Report& report) {
  std::vector<std::string> scenes;
  std::map<std::string, std::vector<const CheckRecord*>> by_scene;
  for (const CheckRecord& check : report.checks) {
    if (!by_scene.count(check.scene)) scenes.push_back(check.scene);
    by_scene[check.scene].push_back(&check);
  }
  std::size_t tests = 0, failures = 0, skipped = 0;
  for (const CheckRecord& check : report.checks) {
    ++tests;
    failures += check.unexpected();
    skipped += !check.unexpected() && check.outcome != CheckOutcome::kPass;
  }
  // An incomplete merge is one failing test case per missing unit, so a CI dashboard shows it.
  tests += report.missing_units.size() + report.failed_scenes.size();
  failures += report.missing_units.size() + report.failed_scenes.size();
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += fmt::format(
      "<testsuites name=\"ccm-suite {}\" tests=\"{}\" failures=\"{}\" skipped=\"{}\" "
      "time=\"{:.3f}\">\n",
      xml_escape(report.scenario_name), tests, failures, skipped, report.times.total_s);
  for (const std::string& scene : scenes) {
    const auto& checks = by_scene[scene];
    std::size_t scene_failures = 0, scene_skipped = 0;
    for (const CheckRecord* check : checks) {
      scene_failures += check->unexpected();
      scene_skipped += !check->unexpected() && check->outcome != CheckOutcome::kPass;
    }
    xml += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\">\n",
        xml_escape(scene), checks.size(), scene_failures, scene_skipped);
    for (const CheckRecord* check : checks) {
      xml += fmt::format("    <testcase classname=\"{}.{}\" name=\"{}\"", xml_escape(scene),
                         xml_escape(check->kind == CheckKind::kClaim ? "claim" : check->method),
                         xml_escape(check->check));
      // Three outcomes for CI dashboards: a pass, a failure (unexpected: a failed check or
      // claim, or an expected failure that passed), and a skip (not measured, or an expected
      // failure, with its reason).
      switch (check->outcome) {
        case CheckOutcome::kSkipped:
          xml += fmt::format("><skipped message=\"{}\"/></testcase>\n", xml_escape(check->message));
          break;
        case CheckOutcome::kExpectedFailure:
          xml += fmt::format("><skipped message=\"{}\"/><system-out>{}</system-out></testcase>\n",
                             xml_escape("expected failure: " + check->expected_reason),
                             xml_escape(check->message));
          break;
        case CheckOutcome::kFail:
        case CheckOutcome::kUnexpectedPass: {
          // A failed frame is not a threshold missed, nor a claim that does not hold: CI tools
          // show the type.
          const char* type = check->outcome == CheckOutcome::kUnexpectedPass ? "unexpected_pass"
                             : check->check == "frames"                      ? "frame_failed"
                             : check->kind == CheckKind::kClaim              ? "claim"
                                                                             : "threshold";
          const std::string message = check->outcome == CheckOutcome::kUnexpectedPass
                                          ? fmt::format("passed although expected to fail ({}): {}",
                                                        check->expected_reason, check->message)
                                          : check->message;
          xml += fmt::format("><failure message=\"{}\" type=\"{}\">{}</failure></testcase>\n",
                             xml_escape(message), type, xml_escape(message));
          break;
        }
        case CheckOutcome::kPass:
          xml +=
              fmt::format("><system-out>{}</system-out></testcase>\n", xml_escape(check->message));
          break;
      }
    }
    xml += "  </testsuite>\n";
  }
  if (!report.failed_scenes.empty()) {
    xml += fmt::format(
        "  <testsuite name=\"failed scenes\" tests=\"{0}\" failures=\"{0}\" errors=\"0\" "
        "skipped=\"0\">\n",
        report.failed_scenes.size());
    for (const FailedSceneRecord& scene : report.failed_scenes)
      xml += fmt::format(
          "    <testcase classname=\"{}\" name=\"scene\"><failure message=\"{}\"/></testcase>\n",
          xml_escape(scene.scene), xml_escape(scene.reason));
    xml += "  </testsuite>\n";
  }
  if (!report.missing_units.empty()) {
    xml += fmt::format(
        "  <testsuite name=\"missing shards\" tests=\"{0}\" failures=\"{0}\" errors=\"0\" "
        "skipped=\"0\">\n",
        report.missing_units.size());
    for (const std::string& unit : report.missing_units)
      xml += fmt::format(
          "    <testcase classname=\"missing\" name=\"{}\"><failure message=\"the unit's shard "
          "did not finish: the report is incomplete\"/></testcase>\n",
          xml_escape(unit));
    xml += "  </testsuite>\n";
  }
  xml += "</testsuites>\n";
  return xml;
}

}  // namespace ccm::reports
