#pragma once
// SIGINT / SIGTERM during `ccm-suite run`. The signal handler only records the signal (an
// async-signal-safe store into a lock-free atomic); the run checks it between frames and
// stages and unwinds with Interrupted, so that ordinary code (not a signal handler) removes
// the staging folder and the previous report stays untouched. A second signal while the
// first is pending terminates the process at once (default action), for a run that does not
// reach its next check soon enough.
#include <stdexcept>

namespace ccm::reports {

// Thrown at the first check after a signal; `signal` is the signal's number.
struct Interrupted : std::runtime_error {
  explicit Interrupted(int signal);
  int signal;
};

// Installs the handlers for SIGINT and SIGTERM for its lifetime (the previous dispositions
// come back afterwards) and clears any pending interrupt, on entry and on exit.
class InterruptHandlers {
 public:
  InterruptHandlers();
  ~InterruptHandlers();
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;
};

// The number of the signal received since the handlers were installed, or 0.
int pending_interrupt() noexcept;
// Throws Interrupted when a signal is pending.
void throw_if_interrupted();

}  // namespace ccm::reports
