#pragma once
// Progress of a run on stderr: on a terminal, one redrawn bar with the current
// scene/method/frame and an ETA; otherwise (CI logs, pipes) plain lines, at most one per
// frame, so logs stay readable. Quiet prints nothing.
#include <chrono>
#include <cstddef>
#include <mutex>
#include <ostream>
#include <string>

namespace ccm::reports {

enum class ProgressStyle { kQuiet, kLines, kBar };

class Progress {
 public:
  Progress(std::ostream& out, ProgressStyle style);
  void begin(std::size_t total_steps);
  // One unit of work finished; `label` says what (e.g. "arm/ccm/bend frame 3/16 render").
  // Thread-safe: parallel stages report as their frames finish.
  void step(const std::string& label);
  void message(const std::string& line);  // a line that stays (clears the bar first)
  // On a terminal only: redraws the bar with `label` in place of the last step's, without
  // counting a step (a long stage that is alive: the reference solve). Lines and quiet print
  // nothing, so CI logs stay as they are.
  void activity(const std::string& label);
  void finish();

  static ProgressStyle style_for(bool quiet, bool is_terminal);

 private:
  std::string eta_text() const;
  void draw_bar(const std::string& label);  // with mutex_ held

  std::ostream& out_;
  ProgressStyle style_;
  std::size_t total_ = 0;
  std::size_t done_ = 0;
  bool bar_drawn_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace ccm::reports
