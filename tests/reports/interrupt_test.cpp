// SIGTERM / SIGINT during `ccm-suite run`: the real program (CCM_SUITE_BINARY, from CMake) is
// started on a scenario that takes several seconds, over a previous complete report with
// --force, and signalled once its staging folder exists. It must exit with 128 + signal,
// leave the previous report byte for byte as it was, and leave no other folder holding a
// report.json that looks complete.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <ccm/reports/exit_codes.hpp>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::fresh_folder;
using testing::read_text;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Every file below `folder` (relative path -> bytes).
std::map<std::string, std::string> snapshot(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder))
    if (entry.is_regular_file())
      files[fs::relative(entry.path(), folder).string()] = read_text(entry.path());
  return files;
}

// Starts the program with `args`; its stdout and stderr go to `log`. Everything is prepared
// before fork(): the child of a multi-threaded process may only make async-signal-safe calls.
pid_t start(const std::vector<std::string>& args, const fs::path& log) {
  static const std::string program = CCM_SUITE_BINARY;
  std::vector<std::string> copy = args;
  std::vector<char*> argv{const_cast<char*>(program.c_str())};
  for (std::string& arg : copy) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    // A test started in the background may have SIGINT ignored or signals blocked, and the
    // child would inherit that; the program is meant to see them as from a terminal.
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// The raw wait status of `pid`; kills it (and fails) after `timeout`.
int wait_for(pid_t pid, std::chrono::seconds timeout) {
  const Clock::time_point until = Clock::now() + timeout;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (Clock::now() > until) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ADD_FAILURE() << "ccm-suite did not finish within " << timeout.count() << " s";
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return status;
}

class Interrupt : public ::testing::TestWithParam<int> {};

TEST_P(Interrupt, KeepsThePreviousReportAndLeavesNoCompleteLookingOne) {
  const int signal_number = GetParam();
  const fs::path folder = fresh_folder();
  const fs::path out = folder / "report";
  const std::string smoke = testing::smoke_scenario().string();

  // A previous complete report.
  const pid_t first = start({"--quiet", "run", "--scenario", smoke, "--out", out.string(),
                             "--scenes", "cylinder", "--methods", "lbs,dqs"},
                            folder / "first.log");
  const int first_status = wait_for(first, std::chrono::seconds(120));
  ASSERT_TRUE(WIFEXITED(first_status) && WEXITSTATUS(first_status) == 0)
      << read_text(folder / "first.log");
  const auto before = snapshot(out);
  ASSERT_TRUE(before.count("report.json"));

  // A run of several seconds: the paper's cylinder at full resolution, a fine bend sweep.
  // The elastic reference's tets are coarse: tetrahedralising and factoring (CGAL Mesh_3,
  // Eigen) cannot be interrupted and take seconds at the default cell size under the
  // sanitizers; its solve checks the interrupt as it goes.
  testing::write_text(folder / "long.toml",
                      "name = \"long\"\nmethods = [\"lbs\", \"dqs\", \"psd\", \"ccm\"]\n"
                      "[[scene]]\nname = \"cylinder\"\nkind = \"cylinder\"\n"
                      "animations = [\"bend\"]\n"
                      "bend = { first_deg = 0.0, last_deg = 150.0, step_deg = 5.0 }\n"
                      "[reference]\ncell_size = 0.5\n");
  const Clock::time_point started = Clock::now();
  const pid_t run = start({"--threads", "2", "run", "--scenario", (folder / "long.toml").string(),
                           "--out", out.string(), "--force"},
                          folder / "run.log");
  const fs::path staging = folder / ("report.partial-" + std::to_string(run));
  while (!fs::exists(staging) && Clock::now() - started < std::chrono::seconds(60) &&
         ::waitpid(run, nullptr, WNOHANG) == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(staging)) << read_text(folder / "run.log");
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(::kill(run, signal_number), 0);
  const Clock::time_point signalled = Clock::now();
  const int status = wait_for(run, std::chrono::seconds(120));
  const std::string log = read_text(folder / "run.log");
  ASSERT_TRUE(WIFEXITED(status)) << "killed by a signal instead of exiting\n" << log;
  EXPECT_EQ(WEXITSTATUS(status), kExitInterrupted + signal_number) << log;
  EXPECT_NE(log.find(signal_number == SIGTERM ? "interrupted by SIGTERM" : "interrupted by SIGINT"),
            std::string::npos)
      << log;
  // It stops at the next frame, not at the end of the run (minutes under the sanitizers,
  // where every frame and load step is 5-10 times slower, hence their longer bound).
#if defined(__SANITIZE_ADDRESS__)
  constexpr auto kPromptStop = std::chrono::seconds(30);
#else
  constexpr auto kPromptStop = std::chrono::seconds(10);
#endif
  EXPECT_LT(Clock::now() - signalled, kPromptStop);

  // The previous report, byte for byte; the staging folder is gone; nothing else anywhere
  // looks like a complete report.
  EXPECT_EQ(snapshot(out), before);
  EXPECT_FALSE(fs::exists(staging));
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.path().filename() != "report.json" || entry.path() == out / "report.json") continue;
    const nlohmann::json json =
        nlohmann::json::parse(read_text(entry.path()), nullptr, /*allow_exceptions=*/false);
    EXPECT_FALSE(json.is_object() && json.value("status", "") == "complete") << entry.path();
  }
  for (const auto& entry : fs::directory_iterator(folder))
    EXPECT_TRUE(entry.is_regular_file() || entry.path() == out) << entry.path();
}

// A signal while the elastic reference is solving (not between frames of a method): the
// solve's check_stop callback holds the interrupt check, so the run stops within a few load
// steps. One method and a fine sweep (301 frames) make the solve most of the run: 10-20 s on
// two cores, so a solve that did not stop would miss the bound by seconds.
TEST(InterruptReference, SignalDuringTheReferenceSolveStopsPromptly) {
  const fs::path folder = fresh_folder();
  testing::write_text(folder / "solve.toml",
                      "name = \"solve\"\nmethods = [\"lbs\"]\n"
                      "[[scene]]\nname = \"cylinder\"\nkind = \"cylinder\"\n"
                      "animations = [\"bend\"]\n"
                      "bend = { first_deg = 0.0, last_deg = 150.0, step_deg = 0.5 }\n"
                      "[reference]\ncell_size = 0.5\n");
  const Clock::time_point started = Clock::now();
  const pid_t run = start({"--threads", "2", "run", "--scenario", (folder / "solve.toml").string(),
                           "--out", (folder / "report").string(), "--no-cache", "--no-images"},
                          folder / "run.log");
  const fs::path staging = folder / ("report.partial-" + std::to_string(run));
  while (!fs::exists(staging) && Clock::now() - started < std::chrono::seconds(60) &&
         ::waitpid(run, nullptr, WNOHANG) == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(staging)) << read_text(folder / "run.log");
  // Tets and factorisation take a fraction of a second at this cell size; then it solves.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  ASSERT_EQ(::kill(run, SIGTERM), 0);
  const Clock::time_point signalled = Clock::now();
  const int status = wait_for(run, std::chrono::seconds(120));
  const std::string log = read_text(folder / "run.log");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), kExitInterrupted + SIGTERM) << log;
#if defined(__SANITIZE_ADDRESS__)
  constexpr auto kPromptStop = std::chrono::seconds(30);
#else
  constexpr auto kPromptStop = std::chrono::seconds(5);
#endif
  EXPECT_LT(Clock::now() - signalled, kPromptStop);
  EXPECT_FALSE(fs::exists(staging));
}

INSTANTIATE_TEST_SUITE_P(Signals, Interrupt, ::testing::Values(SIGTERM, SIGINT),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGTERM ? "SIGTERM" : "SIGINT");
                         });

}  // namespace
}  // namespace ccm::reports

namespace ccm::reports {
namespace {

// The same in-process, deterministically inside a parallel stage: the fault hook raises
// SIGTERM while frame 1 of the cylinder's LBS is being validated (on a worker thread), so
// Interrupted must unwind out of the parallel loop (not become a failed frame).
TEST(InterruptInProcess, SignalDuringParallelValidationStopsTheRun) {
  const fs::path folder = fresh_folder();
  const fs::path out = folder / "report";
  const std::string smoke = testing::smoke_scenario().string();
  ASSERT_EQ(testing::ccm_suite({"--quiet", "run", "--scenario", smoke, "--out", out.string(),
                                "--scenes", "cylinder", "--methods", "lbs", "--no-images"})
                .exit_code,
            0);
  const auto before = snapshot(out);
  std::atomic<int> validated_after_signal{0};
  std::atomic<bool> raised{false};
  CommandLineHooks hooks;
  hooks.before_frame_stage = [&](const FrameStageEvent& event) {
    if (raised) ++validated_after_signal;  // never: the check precedes the hook
    if (event.stage == FrameStage::kValidate && event.frame == 1) {
      raised = true;
      ::raise(SIGTERM);
    }
  };
  const auto result = testing::ccm_suite({"--threads", "2", "run", "--scenario", smoke, "--out",
                                          out.string(), "--force", "--methods", "lbs,ccm"},
                                         hooks);
  EXPECT_EQ(result.exit_code, kExitInterrupted + SIGTERM) << result.err;
  EXPECT_NE(result.err.find("interrupted by SIGTERM"), std::string::npos) << result.err;
  EXPECT_TRUE(raised);
  EXPECT_EQ(validated_after_signal, 0);
  // The run stopped there: no later stage (CCM's frames come after LBS's validation) began.
  EXPECT_NE(result.err.find("cylinder/bend/lbs frame 1/3 deform"), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find("cylinder/bend/ccm"), std::string::npos) << result.err;
  EXPECT_EQ(snapshot(out), before);
  for (const auto& entry : fs::directory_iterator(folder))
    EXPECT_EQ(entry.path(), out) << "left behind: " << entry.path();
}

}  // namespace
}  // namespace ccm::reports
