#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/html_report.hpp>
#include <ccm/reports/markup_escape.hpp>
#include <cmath>
#include <map>
#include <set>

#include "viewer_section.hpp"

namespace ccm::reports {
namespace {

std::string escape(const std::string& text) {
  return markup_escape(text);
}

// Relative paths go into src/href attributes: escape the characters URLs reserve.
std::string url(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '+')
      out += "%2B";
    else if (c == ' ')
      out += "%20";
    else if (c == '#')
      out += "%23";
    else if (c == '?')
      out += "%3F";
    else if (c == '%')
      out += "%25";
    else
      out += c;
  }
  return escape(out);
}

std::string number(const std::optional<double>& value, int precision = 4) {
  if (!value) return "n/a";
  return fmt::format("{:.{}g}", *value, precision);
}

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", sans-serif; margin: 1.5em; color: #222; }
h1 { font-size: 1.5em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; }
td, th { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; vertical-align: top; }
th { background: #f0f0f0; } td.l, th.l { text-align: left; }
.pass { color: #176d1e; font-weight: bold; } .fail { color: #b00020; font-weight: bold; }
.skip { color: #777; } .xfail { color: #a15c00; font-weight: bold; }
.xpass { color: #7a1fa2; font-weight: bold; }
.claims td.l { max-width: 48em; } .improvement { color: #176d1e; } .regression { color: #b00020; }
.plots img { width: 480px; margin: 4px; border: 1px solid #ddd; }
.frames img { width: 72px; height: 72px; margin: 1px; cursor: zoom-in; border: 1px solid #ddd; }
.sheet img { max-width: 100%; border: 1px solid #ddd; }
#viewer { display: none; position: fixed; inset: 0; background: rgba(0,0,0,0.85);
          align-items: center; justify-content: center; flex-direction: column; }
#viewer img { max-width: 92vw; max-height: 86vh; background: white; }
#viewer p { color: white; }
.diffs img { width: 200px; border: 1px solid #ddd; }
.failed-frames td, .failed-frame { color: #b00020; }
.failed-frame { display: inline-block; vertical-align: top; width: 160px; min-height: 72px;
                margin: 1px; padding: 2px; border: 2px solid #b00020; background: #fde8ea;
                font-size: 0.75em; overflow-wrap: anywhere; }
)css";

// Click on a frame thumbnail: show it large; click anywhere to close. No external script.
constexpr const char* kScript = R"js(
function showFrame(link) {
  var viewer = document.getElementById('viewer');
  document.getElementById('viewer-img').src = link.getAttribute('href');
  document.getElementById('viewer-caption').textContent = link.getAttribute('title');
  viewer.style.display = 'flex';
  return false;
}
function hideFrame() { document.getElementById('viewer').style.display = 'none'; }
// After loading, count pictures that failed to load, so a test (or a curious reader with the
// inspector) can tell a complete page from one with missing files.
window.addEventListener('load', function () {
  var broken = 0;
  for (var i = 0; i < document.images.length; ++i) {
    var img = document.images[i];
    if (img.getAttribute('src') && !(img.complete && img.naturalWidth > 0)) ++broken;
  }
  document.body.setAttribute('data-images', String(document.images.length));
  document.body.setAttribute('data-broken-images', String(broken));
});
)js";

struct Summary {
  std::optional<double> worst_volume_ratio;  // farthest from 1
  std::size_t si_frames = 0;
  std::optional<double> worst_rms;
  double total_ms = 0.0;
  std::size_t frames = 0;
  std::optional<std::size_t> sample_vertices;
  std::size_t failed_frames = 0;
};

const char* css_class(CheckOutcome outcome) {
  switch (outcome) {
    case CheckOutcome::kPass:
      return "pass";
    case CheckOutcome::kFail:
      return "fail";
    case CheckOutcome::kExpectedFailure:
      return "xfail";
    case CheckOutcome::kUnexpectedPass:
      return "xpass";
    case CheckOutcome::kSkipped:
      return "skip";
  }
  return "";
}

const char* outcome_text(CheckOutcome outcome) {
  switch (outcome) {
    case CheckOutcome::kPass:
      return "pass";
    case CheckOutcome::kFail:
      return "FAIL";
    case CheckOutcome::kExpectedFailure:
      return "expected failure";
    case CheckOutcome::kUnexpectedPass:
      return "UNEXPECTED PASS";
    case CheckOutcome::kSkipped:
      return "skipped";
  }
  return "";
}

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
      if (auto v = get("rms_to_reference"))
        if (!s.worst_rms || *v > *s.worst_rms) s.worst_rms = v;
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
          "frames {}<br>worst rms to reference {}<br>{:.3f} ms / frame<br>sample vertices "
          "{}{}</td>",
          v.unexpected ? "fail" : (v.expected ? "xfail" : "pass"),
          v.unexpected ? fmt::format("FAIL ({} of {} checks)", v.unexpected, v.total)
          : v.expected ? fmt::format("PASS ({} checks, {} expected failures)", v.total, v.expected)
                       : fmt::format("PASS ({} checks)", v.total),
          number(s.worst_volume_ratio), s.si_frames, number(s.worst_rms),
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

// Failed frames first, in red: their metrics are null and they have no picture, so every
// other section would only show a gap.
void failed_frames_section(std::string& html, const Report& report) {
  const std::size_t failed = report.failed_frame_count();
  if (failed == 0) return;
  std::size_t frames = 0;
  for (const RunRecord& run : report.runs) frames += run.frames.size();
  html += fmt::format(
      "<h2 id=\"failed-frames\" class=\"fail\">{} of {} frames FAILED</h2>\n<p>A stage of these "
      "frames threw; their metrics are null and they have no picture. Every other frame was "
      "measured.</p>\n<table class=\"failed-frames\"><tr><th class=\"l\">run</th><th>frame</th>"
      "<th>angle</th><th class=\"l\">stage</th><th class=\"l\">reason</th></tr>\n",
      failed, frames);
  for (const RunRecord& run : report.runs)
    for (const FrameRecord& frame : run.frames)
      if (frame.failed())
        html += fmt::format(
            "<tr><td class=\"l\">{}</td><td>{}</td><td>{:g}</td><td class=\"l\">{}</td>"
            "<td class=\"l\">{}</td></tr>\n",
            escape(run.key()), frame.index, frame.angle_deg, escape(frame.failed_stage),
            escape(frame.error));
  html += "</table>\n";
}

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

}  // namespace

std::string render_html_report(const Report& report, const ComparisonResult* comparison) {
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  html += fmt::format("<title>ccm-suite report: {}</title>\n", escape(report.scenario_name));
  html += fmt::format("<style>{}</style>\n<script>{}</script>\n</head><body>\n", kStyle, kScript);
  html += fmt::format("<h1>ccm-suite report: {}</h1>\n", escape(report.scenario_name));
  // A merge that lacks shards must not pass for the whole matrix (docs/slurm.md).
  if (report.status == "incomplete")
    html += fmt::format(
        "<p class=\"fail\"><strong>INCOMPLETE</strong>: {} units are missing (their shards did "
        "not finish): {}. Checks and claims cover only the units present.</p>\n",
        report.missing_units.size(),
        escape(fmt::format("{}", fmt::join(report.missing_units, ", "))));
  for (const FailedSceneRecord& scene : report.failed_scenes)
    html += fmt::format(
        "<p class=\"fail\">FAILED scene <strong>{}</strong> (<code>{}</code>): {}; the other "
        "scenes ran.</p>\n",
        escape(scene.scene), escape(scene.path), escape(scene.reason));
  if (report.shard)
    html += fmt::format(
        "<p><strong>Shard {} of {}</strong> (scenario {}): a partial report; merge the shards "
        "with <code>ccm-suite merge</code>.</p>\n",
        report.shard->index, report.shard->count, escape(report.shard->scenario_hash));
  html += fmt::format(
      "<p>ccm-suite {} ({}), created {}; scenario <code>{}</code>; {} cores, {} threads; {}; {}."
      "</p>\n",
      escape(report.suite_version), escape(report.git_revision), escape(report.created_utc),
      escape(report.scenario_source), report.machine.cores, report.machine.threads,
      escape(report.machine.compiler), escape(report.machine.os));
  const StageTimes& t = report.times;
  html += fmt::format(
      "<p>Wall time {:.1f} s: deform {:.1f} s, reference shapes {:.1f} s (volume mesh {:.1f} s, "
      "solving {:.1f} s; {}), validate {:.1f} s, render {:.1f} s, write {:.1f} s.</p>\n",
      t.total_s, t.deform_s, t.reference_s, t.reference_mesh_s, t.reference_solve_s,
      report.reference_cache.folder.empty()
          ? std::string("no cache")
          : fmt::format("cache {}: {} read, {} solved", escape(report.reference_cache.folder),
                        report.reference_cache.hits, report.reference_cache.misses),
      t.validate_s, t.render_s, t.write_s);
  html +=
      "<p><a href=\"#summary\">summary</a> | <a href=\"#plots\">plots</a> | <a "
      "href=\"#sheets\">contact sheets</a> | <a href=\"#frames\">frames</a>";
  if (!report.viewers.empty()) html += " | <a href=\"#viewer3d\">3D viewer</a>";
  if (comparison) html += " | <a href=\"#comparison\">comparison</a>";
  if (report.failed_frame_count()) html += " | <a href=\"#failed-frames\">failed frames</a>";
  if (!report.bench.empty()) html += " | <a href=\"#bench\">benchmarks</a>";
  html += " | <a href=\"report.json\">report.json</a> | <a href=\"junit.xml\">junit.xml</a></p>\n";

  failed_frames_section(html, report);
  if (comparison) comparison_section(html, *comparison);
  summary_section(html, report);
  html += detail::viewer_section(report);

  html += "<h2 id=\"plots\">Metrics against the pose</h2>\n<div class=\"plots\">\n";
  for (const std::string& plot : report.plots)
    html +=
        fmt::format("<a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a>\n", url(plot), escape(plot));
  html += "</div>\n";

  html +=
      "<h2 id=\"sheets\">Contact sheets</h2>\n<p>Methods and the reference as rows; as columns at "
      "most 8 poses spread evenly over the animation, its first and last included (every frame "
      "is in the frames section below). Close-ups look at the joint that moves most; heat maps "
      "share one colour scale per sheet.</p>\n";
  for (const ContactSheetRecord& sheet : report.contact_sheets)
    html += fmt::format(
        "<h3>{} / {} ({} view)</h3>\n<div class=\"sheet\"><a href=\"{}\"><img src=\"{}\" "
        "alt=\"contact sheet\"></a></div>\n",
        escape(sheet.scene), escape(sheet.animation), escape(sheet.view), url(sheet.path),
        url(sheet.path));

  html +=
      "<h2 id=\"frames\">Frames</h2>\n<p>Click a picture to enlarge it.</p>\n<div "
      "class=\"frames\">\n";
  for (const RunRecord& run : report.runs) {
    html += fmt::format("<h3>{} / {} / {}</h3>\n<p>", escape(run.scene), escape(run.method),
                        escape(run.animation));
    const bool clip = is_clip(run);
    for (const FrameRecord& frame : run.frames) {
      if (frame.failed())
        html +=
            fmt::format("<span class=\"failed-frame\" title=\"{0}\">{1} FAILED ({2}): {0}</span>",
                        escape(frame.error), frame_label(frame, clip), escape(frame.failed_stage));
      for (const auto& [view, path] : frame.images) {
        auto metric = [&](const char* name) {
          auto it = frame.metrics.find(name);
          return number(it == frame.metrics.end() ? std::nullopt : it->second);
        };
        const std::string title = fmt::format(
            "{} {} {} {} ({}): volume ratio {}, self-intersections {}, rms to reference {}",
            run.scene, run.method, run.animation, frame_label(frame, clip), view,
            metric("volume_ratio"), metric("self_intersections"), metric("rms_to_reference"));
        html += fmt::format(
            "<a href=\"{0}\" title=\"{1}\" onclick=\"return showFrame(this)\"><img src=\"{0}\" "
            "alt=\"{1}\"></a>",
            url(path), escape(title));
      }
    }
    html += "</p>\n";
  }
  html += "</div>\n";

  if (!report.bench.empty()) {
    html += "<h2 id=\"bench\">Deformer throughput</h2>\n";
    if (!report.bench_plot.empty())
      html += fmt::format("<div class=\"plots\"><img src=\"{}\" alt=\"throughput\"></div>\n",
                          url(report.bench_plot));
  }
  if (!report.warnings.empty()) {
    html += "<h2>Warnings</h2>\n<table>";
    for (const auto& [kind, count] : report.warnings)
      html += fmt::format("<tr><td class=\"l\">{}</td><td>{}</td></tr>", escape(kind), count);
    html += "</table>\n";
  }
  html +=
      "<div id=\"viewer\" onclick=\"hideFrame()\"><img id=\"viewer-img\" alt=\"frame\"><p "
      "id=\"viewer-caption\"></p></div>\n</body></html>\n";
  return html;
}

}  // namespace ccm::reports
