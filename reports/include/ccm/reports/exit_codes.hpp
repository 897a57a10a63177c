#pragma once
// The exit codes of ccm-suite, one per kind of outcome, so that a nightly job can tell a
// regression from a bad baseline from a crash-free internal failure without parsing text.
#include <ccm/core/errors.hpp>
#include <exception>

namespace ccm::reports {

enum ExitCode : int {
  kExitSuccess = 0,
  kExitRegression = 1,     // compare found a regression against the baseline
  kExitUsage = 2,          // bad command line (unknown option, missing argument, bad value)
  kExitBadInput = 3,       // a mesh, rig, weight or skeleton input is missing or malformed
  kExitBadScenario = 4,    // a scenario file is malformed, has a wrong type or an absurd value
  kExitBadReport = 5,      // a report folder / baseline is missing, malformed or of another schema
  kExitFramesFailed = 6,   // the run completed, but some frames failed (marked in the report)
  kExitInternal = 7,       // an unexpected internal error: a bug, reported with its message
  kExitChecksFailed = 8,   // run --fail-on-checks: a check or claim had an unexpected result
  kExitIncomplete = 9,     // merge wrote a report marked incomplete: some shards are missing
  kExitInterrupted = 128,  // plus the signal number (130 for SIGINT, 143 for SIGTERM)
};

// A command-line value that parses but names nothing that exists (no such scene, animation or
// frame): the user's line is wrong, not a file, so it exits kExitUsage.
struct UsageError : InputError {
  using InputError::InputError;
};

// The exit code for an exception escaping a command: the most specific InputError subclass
// decides, anything else is internal.
int exit_code_for(const std::exception& error);

}  // namespace ccm::reports
