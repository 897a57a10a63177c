#pragma once
// The ccm-suite command line (CLI11): run, compare, baseline update, deform, render,
// validate. app/main.cpp only forwards to this, so tests drive the real command line
// in-process.
#include <ccm/reports/frame_stage.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace ccm::reports {

// Returns one of the exit codes of exit_codes.hpp (0 success, 1 regression, 2 usage, 3 bad
// input file, 4 bad scenario, 5 bad report folder, 6 failed frames, 7 internal error), with a
// message on `err` naming the file and the problem.
// `err_is_terminal` selects the progress bar (else plain progress lines).
int run_command_line(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                     bool err_is_terminal = false);

// Seams for the tests, which drive the real command line in-process. The ccm-suite program
// passes none: nothing on its command line or in its environment reaches them.
struct CommandLineHooks {
  FrameStageHook before_frame_stage;  // `run`: see RunOptions::before_frame_stage
};
int run_command_line(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                     bool err_is_terminal, const CommandLineHooks& hooks);

}  // namespace ccm::reports
