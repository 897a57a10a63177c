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
    failures += !check.passed;
    skipped += check.skipped;
  }
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += fmt::format(
      "<testsuites name=\"ccm-suite {}\" tests=\"{}\" failures=\"{}\" skipped=\"{}\" "
      "time=\"{:.3f}\">\n",
      xml_escape(report.scenario_name), tests, failures, skipped, report.times.total_s);
  for (const std::string& scene : scenes) {
    const auto& checks = by_scene[scene];
    std::size_t scene_failures = 0, scene_skipped = 0;
    for (const CheckRecord* check : checks) {
      scene_failures += !check->passed;
      scene_skipped += check->skipped;
    }
    xml += fmt::format(
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\">\n",
        xml_escape(scene), checks.size(), scene_failures, scene_skipped);
    for (const CheckRecord* check : checks) {
      xml += fmt::format("    <testcase classname=\"{}.{}\" name=\"{}\"", xml_escape(scene),
                         xml_escape(check->method), xml_escape(check->check));
      if (check->skipped) {
        xml += fmt::format("><skipped message=\"{}\"/></testcase>\n", xml_escape(check->message));
      } else if (!check->passed) {
        // A failed frame is not a threshold missed: CI tools show the type.
        xml += fmt::format("><failure message=\"{}\" type=\"{}\">{}</failure></testcase>\n",
                           xml_escape(check->message),
                           check->check == "frames" ? "frame_failed" : "threshold",
                           xml_escape(check->message));
      } else {
        xml += fmt::format("><system-out>{}</system-out></testcase>\n", xml_escape(check->message));
      }
    }
    xml += "  </testsuite>\n";
  }
  xml += "</testsuites>\n";
  return xml;
}

}  // namespace ccm::reports
