// `run --bench FILE.json`: deformer throughput read from Google Benchmark JSON and plotted.
#include <gtest/gtest.h>

#include <ccm/reports/bench_results.hpp>
#include <ccm/reports/report_json.hpp>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

namespace fs = std::filesystem;

constexpr const char* kBenchJson = R"({
  "context": {"num_cpus": 2},
  "benchmarks": [
    {"name": "lbs/tbb_threads:2/vertices:1000/real_time", "run_type": "iteration",
     "real_time": 10.0, "time_unit": "us", "items_per_second": 1.0e8, "vertices": 1000},
    {"name": "lbs/tbb_threads:2/vertices:1000/real_time", "run_type": "iteration",
     "real_time": 4.0, "time_unit": "us", "items_per_second": 3.0e8, "vertices": 1000,
     "pairs": NaN, "ratio": -inf},
    {"name": "lbs/tbb_threads:2/vertices:100000/real_time", "run_type": "iteration",
     "real_time": 500.0, "time_unit": "us", "items_per_second": 2.0e8, "vertices": 100000},
    {"name": "BM_Deform/ccm/4000", "run_type": "iteration", "real_time": 2.0, "time_unit": "ms"},
    {"name": "lbs_bind/vertices:1000/real_time", "run_type": "iteration", "real_time": 1.0,
     "time_unit": "ms", "vertices": 1000},
    {"name": "lbs/tbb_threads:2/vertices:1000/real_time_mean", "run_type": "aggregate",
     "real_time": 10.0, "time_unit": "us", "items_per_second": 1.0e8},
    {"name": "stream_copy/1024", "run_type": "iteration", "real_time": 1.0, "time_unit": "ms"}
  ]
})";

TEST(BenchSection, ReadsDeformerThroughputAndSkipsTheRest) {
  const fs::path path = testing::fresh_folder() / "bench.json";
  testing::write_text(path, kBenchJson);
  const std::vector<BenchPoint> points = read_deformer_throughput(path);
  ASSERT_EQ(points.size(), 3u);  // by series label, then mesh size
  EXPECT_EQ(points[0].method, "ccm");
  EXPECT_DOUBLE_EQ(points[0].vertices, 4000.0);
  EXPECT_DOUBLE_EQ(points[0].vertices_per_second, 4000.0 / 2e-3);  // from real_time
  EXPECT_EQ(points[1].method, "lbs (2 threads)");
  EXPECT_DOUBLE_EQ(points[1].vertices, 1000.0);
  EXPECT_DOUBLE_EQ(points[1].vertices_per_second, 2.0e8);  // median of two repetitions
  EXPECT_DOUBLE_EQ(points[2].vertices, 100000.0);
  EXPECT_DOUBLE_EQ(points[2].vertices_per_second, 2.0e8);
}

TEST(BenchSection, BadFilesNameTheFile) {
  const fs::path folder = testing::fresh_folder();
  testing::write_text(folder / "empty.json", R"({"benchmarks": []})");
  testing::write_text(folder / "broken.json", R"({"benchmarks": [)");
  for (const char* name : {"empty.json", "broken.json", "absent.json"}) {
    try {
      read_deformer_throughput(folder / name);
      FAIL() << name;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(name), std::string::npos) << error.what();
    }
  }
}

TEST(BenchSection, RunWithBenchAddsThePlot) {
  const fs::path folder = testing::fresh_folder();
  testing::write_text(folder / "bench.json", kBenchJson);
  const fs::path out = folder / "report";
  const auto result =
      testing::ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(),
                          "--out", out.string(), "--scenes", "cylinder", "--methods", "lbs",
                          "--no-images", "--bench", (folder / "bench.json").string()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Report report = read_report_folder(out);
  EXPECT_EQ(report.bench.size(), 3u);
  ASSERT_FALSE(report.bench_plot.empty());
  EXPECT_NE(testing::read_text(out / report.bench_plot).find("<svg"), std::string::npos);
  EXPECT_NE(testing::read_text(out / "index.html").find("Deformer throughput"), std::string::npos);
}

}  // namespace
}  // namespace ccm::reports
