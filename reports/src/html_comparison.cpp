// index.html's comparison with a baseline (ccm-suite compare).
#include <fmt/format.h>

#include "html_parts.hpp"

namespace ccm::reports::detail {

void comparison_section(std::string& html, const ComparisonResult& c) {
  html += "<h2 id=\"comparison\">Comparison with the baseline</h2>\n";
  html += fmt::format(
      "<p>Baseline <code>{}</code>: <span class=\"{}\">{}</span>; {} metric values and {} images "
      "compared.</p>\n",
      escape(c.baseline_folder), c.regressed() ? "fail" : "pass",
      c.regressed() ? fmt::format("{} REGRESSIONS", c.regression_count())
                    : std::string("no regression"),
      c.metrics_compared, c.images_compared);
  if (!c.presence.empty()) {
    html +=
        "<table><tr><th class=\"l\">what</th><th class=\"l\">item</th><th "
        "class=\"l\">status</th></tr>\n";
    for (const PresenceChange& p : c.presence)
      html += fmt::format(
          "<tr><td class=\"l\">{}</td><td class=\"l\">{}</td><td class=\"l {}\">{}</td></tr>\n",
          escape(p.what), escape(p.item), p.missing ? "regression" : "",
          p.missing ? "missing (regression)" : "new");
    html += "</table>\n";
  }
  if (!c.verdicts.empty()) {
    html +=
        "<table><tr><th class=\"l\">check or claim</th><th class=\"l\">baseline</th><th "
        "class=\"l\">current</th><th class=\"l\">measured now</th></tr>\n";
    for (const VerdictChange& v : c.verdicts)
      html += fmt::format(
          "<tr><td class=\"l\">{}</td><td class=\"l {}\">{}</td><td class=\"l {}\">{}{}</td><td "
          "class=\"l\">{}</td></tr>\n",
          escape(v.item), v.baseline ? css_class(*v.baseline) : "",
          v.baseline ? outcome_text(*v.baseline) : "new", css_class(v.current),
          outcome_text(v.current), v.regression() ? " (REGRESSION)" : "", escape(v.message));
    html += "</table>\n";
  }
  if (!c.failed_frames.empty()) {
    html +=
        "<table><tr><th class=\"l\">failed frame</th><th>angle</th><th class=\"l\">stage</th>"
        "<th class=\"l\">reason</th><th class=\"l\">verdict</th></tr>\n";
    for (const FailedFrameChange& f : c.failed_frames)
      html += fmt::format(
          "<tr><td class=\"l\">{} frame {}</td><td>{:g}</td><td class=\"l\">{}</td>"
          "<td class=\"l\">{}</td><td class=\"l {}\">{}</td></tr>\n",
          escape(f.run), f.frame, f.angle_deg, escape(f.stage), escape(f.error),
          f.regression() ? "regression" : (f.failed_in_current ? "fail" : "improvement"),
          f.regression() ? "failed (REGRESSION)"
                         : (f.failed_in_current ? "still failing (failed in the baseline too)"
                                                : "recovered (failed in the baseline)"));
    html += "</table>\n";
  }
  if (!c.metric_changes.empty()) {
    html +=
        "<table><tr><th class=\"l\">run</th><th>frame</th><th>angle</th><th class=\"l\">metric</th>"
        "<th>baseline</th><th>current</th><th>delta</th><th>allowed</th><th "
        "class=\"l\">verdict</th></tr>\n";
    for (const MetricChange& m : c.metric_changes) {
      const std::string delta = m.baseline && m.current
                                    ? fmt::format("{:+.4g}", *m.current - *m.baseline)
                                    : std::string("-");
      html += fmt::format(
          "<tr><td class=\"l\">{}</td><td>{}</td><td>{:g}</td><td class=\"l\">{}</td><td>{}</td>"
          "<td>{}</td><td>{}</td><td>{:.3g}</td><td class=\"l {}\">{}</td></tr>\n",
          escape(m.run), m.frame, m.angle_deg, escape(m.metric), number(m.baseline, 6),
          number(m.current, 6), delta, m.allowed, to_string(m.verdict), to_string(m.verdict));
    }
    html += "</table>\n";
  }
  if (!c.images.empty()) {
    html +=
        "<table class=\"diffs\"><tr><th class=\"l\">frame</th><th>reference</th><th>new</th>"
        "<th>diff</th><th class=\"l\">result</th></tr>\n";
    for (const ImageChange& i : c.images) {
      // The comparison copies the baseline image into the report: every link of the folder is
      // relative, so a moved or archived report keeps working. A copy that failed is named,
      // never linked by its absolute path (that link would break with the folder's move).
      const std::string baseline_cell =
          i.baseline_copy_path.empty()
              ? fmt::format("not copied into the report: {}", escape(i.baseline_path))
              : fmt::format("<img src=\"{}\" alt=\"baseline\">", url(i.baseline_copy_path));
      html += fmt::format(
          "<tr><td class=\"l\">{} frame {} ({})</td><td>{}</td>"
          "<td><img src=\"{}\" alt=\"current\"></td><td>{}</td><td class=\"l "
          "{}\">{}<br>{}</td></tr>\n",
          escape(i.run), i.frame, escape(i.view), baseline_cell, url(i.current_path),
          i.diff_path.empty() ? std::string("-")
                              : fmt::format("<img src=\"{}\" alt=\"diff\">", url(i.diff_path)),
          i.passed ? "" : "regression",
          i.passed ? (i.warned ? "changed (within tolerance)" : "changed") : "REGRESSION",
          escape(i.summary));
    }
    html += "</table>\n";
  }
}

}  // namespace ccm::reports::detail
