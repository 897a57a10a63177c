#include <fmt/format.h>
#include <signal.h>

#include <atomic>
#include <ccm/reports/interrupt.hpp>
#include <utility>

namespace ccm::reports {
namespace {

// A signal handler may only touch lock-free atomics (or volatile sig_atomic_t).
std::atomic<int> g_pending{0};
static_assert(std::atomic<int>::is_always_lock_free);

struct sigaction g_previous_int;
struct sigaction g_previous_term;

extern "C" void on_interrupt(int signal_number) {
  if (g_pending.exchange(signal_number) != 0) {
    // The second signal: the user does not want to wait for the next check. Only
    // async-signal-safe calls here (sigaction, raise).
    struct sigaction default_action {};
    default_action.sa_handler = SIG_DFL;
    sigemptyset(&default_action.sa_mask);
    sigaction(signal_number, &default_action, nullptr);
    raise(signal_number);
  }
}

}  // namespace

Interrupted::Interrupted(int signal_number)
    : std::runtime_error(fmt::format("interrupted by {}", signal_number == SIGINT    ? "SIGINT"
                                                          : signal_number == SIGTERM ? "SIGTERM"
                                                                                     : "a signal")),
      signal(signal_number) {}

InterruptHandlers::InterruptHandlers() {
  g_pending.store(0);
  struct sigaction action {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  // Restart interrupted system calls: a write in progress finishes, the run notices the
  // signal at its next check instead of failing on EINTR somewhere deep in a library.
  action.sa_flags = SA_RESTART;
  // A signal the parent chose to ignore stays ignored (a background job started by a
  // non-interactive shell ignores SIGINT, so that a Ctrl-C meant for the shell spares it).
  for (const auto& [signal_number, previous] :
       {std::pair{SIGINT, &g_previous_int}, std::pair{SIGTERM, &g_previous_term}}) {
    sigaction(signal_number, nullptr, previous);
    if (previous->sa_handler != SIG_IGN) sigaction(signal_number, &action, nullptr);
  }
}

InterruptHandlers::~InterruptHandlers() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  // Handled: a later library call in this process (tests run many) must not see it.
  g_pending.store(0);
}

int pending_interrupt() noexcept {
  return g_pending.load();
}

void throw_if_interrupted() {
  if (const int signal_number = pending_interrupt()) throw Interrupted(signal_number);
}

}  // namespace ccm::reports
