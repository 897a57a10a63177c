// index.html's summary: whether the paper's claims hold, then per scene and method the worst
// figures and the verdict of its checks, then every check.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "html_parts.hpp"

namespace ccm::reports::detail {
namespace {

struct Summary {
  std::optional<double> worst_volume_ratio;  // farthest from 1
  std::size_t si_frames = 0;
  std::optional<double> worst_shape_rms;
  double total_ms = 0.0;
  std::size_t frames = 0;
  std::optional<std::size_t> sample_vertices;
  std::size_t failed_frames = 0;
};

// The claims of the paper first: they decide whether the method keeps its promise.
void claims_table(std::string& html, const Report& report) {
  std::size_t claims = 0, holding = 0;
  for (const CheckRecord& check : report.checks)
    if (check.kind == CheckKind::kClaim) {
      ++claims;
      holding += check.outcome == CheckOutcome::kPass;
    }
  if (claims == 0) return;
  html += fmt::format(
      "<h3 id=\"claims\">Claims: {} of {} hold</h3>\n<table class=\"claims\"><tr><th "
      "class=\"l\">claim</th><th class=\"l\">scene</th><th class=\"l\">frames</th><th "
      "class=\"l\">measured</th><th class=\"l\">result</th><th>margin</th></tr>\n",
      holding, claims);
  for (const CheckRecord& check : report.checks) {
    if (check.kind != CheckKind::kClaim) continue;
    const bool holds = check.outcome == CheckOutcome::kPass;
    html += fmt::format(
        "<tr><td class=\"l\"><b>{}</b><br><code>{}</code></td><td class=\"l\">{}</td><td "
        "class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l {}\">{}</td><td>{}</td></tr>\n",
        escape(check.statement), escape(check.check), escape(check.scene), escape(check.range),
        escape(check.message), css_class(check.outcome),
        check.skipped() ? "not evaluated" : (holds ? "holds" : "FAILS"),
        check.margin ? fmt::format("{:+.4g}", *check.margin) : std::string("-"));
  }
  html += "</table>\n";
}

}  // namespace

void summary_section(std::string& html, const Report& report) {
  std::vector<std::string> scenes, methods;
  std::map<std::pair<std::string, std::string>, Summary> cells;
  for (const RunRecord& run : report.runs) {
    if (std::find(scenes.begin(), scenes.end(), run.scene) == scenes.end())
      scenes.push_back(run.scene);
    if (std::find(methods.begin(), methods.end(), run.method) == methods.end())
      methods.push_back(run.method);
    Summary& s = cells[{run.scene, run.method}];
    s.sample_vertices = run.sample_vertices;
    for (const FrameRecord& frame : run.frames) {
      ++s.frames;
      s.failed_frames += frame.failed();
      s.total_ms += frame.frame_ms;
      auto get = [&](const char* name) -> std::optional<double> {
        auto it = frame.metrics.find(name);
        return it == frame.metrics.end() ? std::nullopt : it->second;
      };
      if (auto v = get("volume_ratio"))
        if (!s.worst_volume_ratio || std::abs(*v - 1.0) > std::abs(*s.worst_volume_ratio - 1.0))
          s.worst_volume_ratio = v;
      if (auto v = get("self_intersections"); v && *v > 0.0) ++s.si_frames;
      if (auto v = get("surface_distance_rms"))
        if (!s.worst_shape_rms || *v > *s.worst_shape_rms) s.worst_shape_rms = v;
    }
  }
  // Per scene x method: unexpected results, expected failures, checks.
  struct Verdict {
    int unexpected = 0, expected = 0, total = 0;
  };
  std::map<std::pair<std::string, std::string>, Verdict> verdicts;
  for (const CheckRecord& check : report.checks) {
    if (check.kind == CheckKind::kClaim) continue;
    Verdict& v = verdicts[{check.scene, check.method}];
    v.unexpected += check.unexpected();
    v.expected += check.outcome == CheckOutcome::kExpectedFailure;
    v.total += 1;
  }
  html += "<h2 id=\"summary\">Summary</h2>\n";
  claims_table(html, report);
  html += "<table class=\"summary\"><tr><th class=\"l\">method</th>";
  for (const std::string& scene : scenes) html += fmt::format("<th>{}</th>", escape(scene));
  html += "</tr>\n";
  for (const std::string& method : methods) {
    html += fmt::format("<tr><th class=\"l\">{}</th>", escape(method));
    for (const std::string& scene : scenes) {
      auto it = cells.find({scene, method});
      if (it == cells.end()) {
        html += "<td>-</td>";
        continue;
      }
      const Summary& s = it->second;
      const Verdict v = verdicts[{scene, method}];
      html += fmt::format(
          "<td><span class=\"{}\">{}</span><br>worst volume ratio {}<br>self-intersecting "
          "frames {}<br>worst shape distance to reference (rms) {}<br>{:.3f} ms / frame<br>sample "
          "vertices "
          "{}{}</td>",
          v.unexpected ? "fail" : (v.expected ? "xfail" : "pass"),
          v.unexpected ? fmt::format("FAIL ({} of {} checks)", v.unexpected, v.total)
          : v.expected ? fmt::format("PASS ({} checks, {} expected failures)", v.total, v.expected)
                       : fmt::format("PASS ({} checks)", v.total),
          number(s.worst_volume_ratio), s.si_frames, number(s.worst_shape_rms),
          s.frames ? s.total_ms / static_cast<double>(s.frames) : 0.0,
          s.sample_vertices ? std::to_string(*s.sample_vertices) : std::string("-"),
          s.failed_frames ? fmt::format("<br><span class=\"fail\">{} of {} frames FAILED</span>",
                                        s.failed_frames, s.frames)
                          : std::string());
    }
    html += "</tr>\n";
  }
  html +=
      "</table>\n<table class=\"checks\"><tr><th class=\"l\">scene</th><th "
      "class=\"l\">method</th><th class=\"l\">check</th><th class=\"l\">kind</th><th "
      "class=\"l\">frames</th><th class=\"l\">result</th><th class=\"l\">detail</th></tr>\n";
  for (const CheckRecord& check : report.checks) {
    if (check.kind == CheckKind::kClaim) continue;
    html += fmt::format(
        "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l\">{}</td><td "
        "class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l {}\">{}</td><td "
        "class=\"l\">{}{}</td></tr>\n",
        escape(check.scene), escape(check.method), escape(check.check), to_string(check.kind),
        escape(check.range), css_class(check.outcome), outcome_text(check.outcome),
        escape(check.message),
        check.expected_reason.empty()
            ? std::string()
            : fmt::format("<br><em>expected to fail: {}</em>", escape(check.expected_reason)));
  }
  html += "</table>\n";
}

}  // namespace ccm::reports::detail
