#pragma once
// Shared helpers of the reports tests: a fresh folder per test, the smoke scenario, and the
// real command line run in-process.
#include <gtest/gtest.h>

#include <ccm/reports/command_line.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ccm::reports::testing {

inline std::filesystem::path smoke_scenario() {
  return std::filesystem::path(CCM_SOURCE_DIR) / "tests/reports/data/smoke.toml";
}

// An empty folder named after the running test, below the build tree.
inline std::filesystem::path fresh_folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path folder = std::filesystem::path(CCM_BINARY_DIR) / "reports-tests" /
                                       (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// `hooks` are the command line's test seams (fault injection), never set by the program.
inline CommandResult ccm_suite(std::vector<std::string> args, const CommandLineHooks& hooks = {}) {
  args.insert(args.begin(), "ccm-suite");
  std::ostringstream out, err;
  CommandResult result;
  result.exit_code = run_command_line(args, out, err, false, hooks);
  result.out = out.str();
  result.err = err.str();
  return result;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace ccm::reports::testing
