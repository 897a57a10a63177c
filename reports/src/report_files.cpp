#include <fmt/format.h>

#include <ccm/reports/html_report.hpp>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/junit_report.hpp>
#include <ccm/reports/report_files.hpp>
#include <ccm/reports/report_folder.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/util/atomic_file.hpp>

namespace ccm::reports {

namespace fs = std::filesystem;

void write_report_files(const Report& report, const fs::path& folder,
                        const ComparisonResult* comparison) {
  write_text_atomically(folder / "report.json", report_to_json_text(report), Overwrite::kYes);
  write_text_atomically(folder / "junit.xml", render_junit_xml(report), Overwrite::kYes);
  write_text_atomically(folder / "index.html", render_html_report(report, comparison),
                        Overwrite::kYes);
}

void update_baseline(const fs::path& current, const fs::path& baseline) {
  // Only a complete, schema-valid report becomes a baseline, and not one with failed frames:
  // those would then compare as "still failing" instead of as regressions.
  if (const std::size_t failed = read_report_folder(current).failed_frame_count())
    throw ReportError(fmt::format(
        "{}: {} frames failed (see its index.html); a report with failed frames cannot become "
        "the baseline",
        current.string(), failed));
  ReportFolder target(baseline, /*replace=*/true);
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(current, ec)) {
    throw_if_interrupted();
    const std::string name = entry.path().filename().string();
    if (name == "compare" || name == "compare.json") continue;
    fs::copy(entry.path(), target.staging() / name,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
    if (ec)
      throw InputError(fmt::format("{}: cannot copy into the baseline {}: {}",
                                   entry.path().string(), baseline.string(), ec.message()));
  }
  if (ec)
    throw InputError(
        fmt::format("{}: cannot list the report folder: {}", current.string(), ec.message()));
  // The HTML of a baseline must not show a comparison that belongs to another run.
  const Report report = read_report_folder(target.staging());
  write_report_files(report, target.staging());
  throw_if_interrupted();
  target.commit();
}

}  // namespace ccm::reports
