#include "background_writes.hpp"

#include <ccm/renderers/image_io.hpp>

#include "frame_stages.hpp"

namespace ccm::reports::detail {

BackgroundWrites::~BackgroundWrites() {
  try {
    group_.wait();
  } catch (...) {
  }
}

std::size_t BackgroundWrites::png(render::Image image, std::filesystem::path path) {
  // Quantising on the task too: the caller's thread only moves the picture.
  return run(
      [image = std::move(image), path = std::move(path)] {
        // Inside the run's own folder, which the run was allowed to (re)write as a whole.
        render::write_png(image, path, Overwrite::kYes);
      });
}

std::size_t BackgroundWrites::run(std::function<void()> write) {
  StageTimer timer(caller_s_);
  if (pending_ >= limit_) drain();
  const std::size_t ticket = next_ticket_++;
  ++pending_;
  group_.run([this, ticket, write = std::move(write)] {
    try {
      write();
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex_);
      failures_[ticket] = std::current_exception();
    }
  });
  return ticket;
}

void BackgroundWrites::drain() {
  group_.wait();
  pending_ = 0;
}

std::map<std::size_t, std::exception_ptr> BackgroundWrites::wait() {
  StageTimer timer(caller_s_);
  drain();
  const std::lock_guard<std::mutex> lock(mutex_);
  return std::exchange(failures_, {});
}

void BackgroundWrites::rethrow_first() {
  const std::map<std::size_t, std::exception_ptr> failures = wait();
  if (!failures.empty()) std::rethrow_exception(failures.begin()->second);
}

}  // namespace ccm::reports::detail
