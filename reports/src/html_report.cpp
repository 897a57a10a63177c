// index.html: the page, its style and script, the header, the failed frames, plots, sheets and
// frames; the summary and the comparison are sections of their own files (html_parts.hpp).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/html_report.hpp>

#include "html_parts.hpp"
#include "viewer_section.hpp"

namespace ccm::reports {
namespace {

using detail::escape;
using detail::number;
using detail::url;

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
  if (comparison) detail::comparison_section(html, *comparison);
  detail::summary_section(html, report);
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
            "{} {} {} {} ({}): volume ratio {}, self-intersections {}, shape distance to "
            "reference (rms) {}",
            run.scene, run.method, run.animation, frame_label(frame, clip), view,
            metric("volume_ratio"), metric("self_intersections"), metric("surface_distance_rms"));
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
