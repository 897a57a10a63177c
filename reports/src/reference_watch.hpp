#pragma once
// Private to reports: the check_stop callback of one reference solve (a clip's pose sequence,
// or one sample pose). The solver calls it before every load step and every few iterations,
// so it is where a long solve can be stopped: a pending SIGINT / SIGTERM first (Interrupted
// ends the run), then the scenario's time budget ([reference] budget_s: ReferenceBudgetExceeded
// leaves that clip without reference, the methods still run), then a progress report for a
// terminal. Its clock starts when the watch is made, before the solver is built if this
// solve is the one that builds it: the budget bounds what the clip costs.
#include <chrono>
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace ccm::reports::detail {

// A solve that passed its budget; what() is the reason its metrics are null, beginning with
// "reference_budget".
struct ReferenceBudgetExceeded : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What a running solve reports, a few times a second at most.
struct ReferenceActivity {
  std::string what;  // "cylinder/bend", "cylinder sample"
  std::size_t frames = 0;
  double elapsed_s = 0.0;
  double budget_s = 0.0;
};
using ReferenceActivityFunction = std::function<void(const ReferenceActivity&)>;

class ReferenceWatch {
 public:
  // `activity` may be empty (nothing reported).
  ReferenceWatch(std::string what, std::size_t frames, double budget_s,
                 ReferenceActivityFunction activity);

  // The interrupt, then the budget. Thread-safe: parallel per-frame solves call it.
  void check() const;
  // check(), then the activity report when the last one is old enough. For the one thread of
  // a sequential solve (the elastic solver's check_stop).
  void operator()();

  double elapsed_s() const;
  // The reason of a solve that passed its budget (ReferenceBudgetExceeded's message).
  std::string budget_reason() const;

 private:
  using Clock = std::chrono::steady_clock;
  std::string what_;
  std::size_t frames_;
  double budget_s_;
  ReferenceActivityFunction activity_;
  Clock::time_point start_;
  Clock::time_point last_report_;
};

}  // namespace ccm::reports::detail
