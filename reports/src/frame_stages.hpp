#pragma once
// What every stage of every frame of a run shares (internal): the timer of the stage's bucket,
// the check at its start (interrupt, test seam), the guard that turns a throwing stage into a
// failed frame while the matrix goes on, and what a frame's record then holds.
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/matrix_run.hpp>
#include <ccm/reports/report.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <chrono>
#include <exception>
#include <string>

#include "reference_provider.hpp"

namespace ccm::reports::detail {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Adds the time of a scope to one stage's total.
class StageTimer {
 public:
  explicit StageTimer(double& total) : total_(total), start_(Clock::now()) {}
  ~StageTimer() { total_ += seconds_since(start_); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  double& total_;
  Clock::time_point start_;
};

// Checked at the start of every stage of every frame: a pending SIGINT/SIGTERM ends the run
// (Interrupted propagates out of the parallel loops), then the test seam may inject a fault.
inline void enter_stage(const RunOptions& options, const FrameStageEvent& event) {
  throw_if_interrupted();
  if (options.before_frame_stage) options.before_frame_stage(event);
}

// Runs `body` as `stage` of `frame`, unless the frame failed already. Anything it throws
// except an interrupt fails the frame with the exception's message. Returns whether the
// stage completed. Each frame has its own record, so the parallel stages may call it.
template <class Body>
bool guard_stage(FrameRecord& frame, FrameStage stage, Body&& body) {
  if (frame.failed()) return false;
  try {
    body();
    return true;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& error) {
    frame.error = error.what();
  } catch (...) {
    frame.error = "an exception that is not a std::exception";
  }
  frame.failed_stage = to_string(stage);
  if (frame.error.empty()) frame.error = "an exception without a message";
  return false;
}

// The reference's own figures, beside every method's metrics in every frame (null with a
// reason when undefined); `own` is null when the frame has no reference shape to measure.
void add_reference_metrics(const ReferenceFrame& reference, const validators::FrameMetrics* own,
                           FrameRecord& record);

// A failed frame's metrics are all null, with the failure as their reason (no number from a
// stage that did not finish), under every name the run's other frames and the validators
// define, so that tables, checks and compare all see the gap. It keeps no images.
void null_failed_frames(RunRecord& record);

}  // namespace ccm::reports::detail
