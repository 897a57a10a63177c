#include "reference_watch.hpp"

#include <fmt/format.h>

#include <ccm/reports/interrupt.hpp>
#include <utility>

namespace ccm::reports::detail {
namespace {

// A terminal redraw a few times a second reads as live; more only costs the solver.
constexpr std::chrono::milliseconds kReportEvery{250};

}  // namespace

ReferenceWatch::ReferenceWatch(std::string what, std::size_t frames, double budget_s,
                               ReferenceActivityFunction activity)
    : what_(std::move(what)),
      frames_(frames),
      budget_s_(budget_s),
      activity_(std::move(activity)),
      start_(Clock::now()),
      last_report_(start_) {}

double ReferenceWatch::elapsed_s() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

std::string ReferenceWatch::budget_reason() const {
  return fmt::format(
      "reference_budget: the reference of {} ({} frames) passed its budget of {:g} s "
      "([reference] budget_s)",
      what_, frames_, budget_s_);
}

void ReferenceWatch::check() const {
  throw_if_interrupted();
  if (elapsed_s() > budget_s_) throw ReferenceBudgetExceeded(budget_reason());
}

void ReferenceWatch::operator()() {
  check();
  if (!activity_) return;
  const Clock::time_point now = Clock::now();
  if (now - last_report_ < kReportEvery) return;
  last_report_ = now;
  activity_({what_, frames_, elapsed_s(), budget_s_});
}

}  // namespace ccm::reports::detail
