#pragma once
// Deformer throughput from a Google Benchmark JSON file (bench/'s output, e.g.
// `ccm-bench --benchmark_out=bench.json`), for the report's vertices/s vs mesh size plot.
#include <ccm/reports/report.hpp>
#include <filesystem>
#include <vector>

namespace ccm::reports {

// Reads every iteration entry whose name contains a method (lbs, dqs, psd, ccm; with or
// without a "BM_Deform/" prefix), a vertex count ("vertices" counter or a "vertices:N" /
// trailing "/N" argument) and a throughput (items_per_second, else vertices / real_time).
// Bind benchmarks ("<method>_bind") are skipped. The thread count ("tbb_threads:N") goes into
// the series label; repetitions of one benchmark give their median. Throws InputError naming the
// file when it is unreadable, not Google Benchmark JSON, or holds no deformer entry.
std::vector<BenchPoint> read_deformer_throughput(const std::filesystem::path& path);

}  // namespace ccm::reports
