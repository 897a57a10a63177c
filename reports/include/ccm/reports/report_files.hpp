#pragma once
// Writes a report folder's documents (report.json, index.html, junit.xml), each atomically.
#include <ccm/reports/report.hpp>
#include <ccm/reports/report_comparison.hpp>
#include <filesystem>

namespace ccm::reports {

void write_report_files(const Report& report, const std::filesystem::path& folder,
                        const ComparisonResult* comparison = nullptr);

// Copies a complete report folder to `baseline` (replacing it atomically), leaving out the
// comparison artefacts of `compare`. Throws ReportError when `current` is not a complete
// report or has failed frames, InputError when the copy fails, Interrupted (before the old
// baseline is touched) after SIGINT/SIGTERM while InterruptHandlers are installed.
void update_baseline(const std::filesystem::path& current, const std::filesystem::path& baseline);

}  // namespace ccm::reports
