#include <fmt/format.h>

#include <ccm/reports/progress.hpp>

namespace ccm::reports {

Progress::Progress(std::ostream& out, ProgressStyle style) : out_(out), style_(style) {}

ProgressStyle Progress::style_for(bool quiet, bool is_terminal) {
  if (quiet) return ProgressStyle::kQuiet;
  return is_terminal ? ProgressStyle::kBar : ProgressStyle::kLines;
}

void Progress::begin(std::size_t total_steps) {
  total_ = total_steps;
  done_ = 0;
  start_ = std::chrono::steady_clock::now();
}

std::string Progress::eta_text() const {
  if (done_ == 0) return "ETA --:--";
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double remaining = elapsed / static_cast<double>(done_) *
                           static_cast<double>(total_ > done_ ? total_ - done_ : 0);
  const long seconds = static_cast<long>(remaining + 0.5);
  return fmt::format("ETA {:02d}:{:02d}", seconds / 60, seconds % 60);
}

void Progress::step(const std::string& label) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (style_ == ProgressStyle::kQuiet) return;
  if (style_ == ProgressStyle::kLines) {
    const double fraction =
        total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
    out_ << fmt::format("[{}/{}] {:3.0f}% {} ({})\n", done_, total_, 100.0 * fraction, label,
                        eta_text());
    out_.flush();
    return;
  }
  draw_bar(label);
}

void Progress::activity(const std::string& label) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (style_ == ProgressStyle::kBar) draw_bar(label);
}

void Progress::draw_bar(const std::string& label) {
  const double fraction =
      total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_);
  constexpr int kWidth = 28;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '-');
  std::string text = fmt::format("\r[{}] {:3.0f}% {} {}", bar, 100.0 * fraction, eta_text(), label);
  if (text.size() < 110) text.append(110 - text.size(), ' ');
  out_ << text;
  out_.flush();
  bar_drawn_ = true;
}

void Progress::message(const std::string& line) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (style_ == ProgressStyle::kQuiet) return;
  if (bar_drawn_) out_ << "\r" << std::string(110, ' ') << "\r";
  out_ << line << "\n";
  bar_drawn_ = false;
  out_.flush();
}

void Progress::finish() {
  if (style_ == ProgressStyle::kBar && bar_drawn_) out_ << "\n";
  bar_drawn_ = false;
  out_.flush();
}

}  // namespace ccm::reports
