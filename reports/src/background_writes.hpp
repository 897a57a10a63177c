#pragma once
// Files a run writes while it goes on: encoding a PNG is most of what writing a report costs,
// and one picture's encoding does not need the next picture, so the render step hands its
// pictures (and the 3D viewer's data) to TBB tasks and keeps rendering. (internal)
//
// Bounded: at most `limit` pictures wait or are being encoded; the next one first drains the
// queue, the caller's thread taking part (with one TBB thread that is where every write runs,
// so nothing depends on a worker). Errors are kept per write, in the order of the calls, for
// the caller to attribute: a frame's picture fails that frame, anything else the run.
// The files are the same whatever the thread count: each write is one whole file, atomic.
#include <tbb/task_group.h>

#include <ccm/renderers/image.hpp>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>

namespace ccm::reports::detail {

class BackgroundWrites {
 public:
  explicit BackgroundWrites(std::size_t limit = 8) : limit_(limit ? limit : 1) {}
  // Waits for what is still running (an interrupt or error unwinding past the writes): no
  // task outlives what it writes into.
  ~BackgroundWrites();
  BackgroundWrites(const BackgroundWrites&) = delete;
  BackgroundWrites& operator=(const BackgroundWrites&) = delete;

  // Queues the PNG of `image` at `path` (render::write_png); returns the write's ticket.
  std::size_t png(render::Image image, std::filesystem::path path);
  // Queues any write (it must own or outlive what it reads until wait()).
  std::size_t run(std::function<void()> write);

  // Waits for every queued write. Returns the failed ones' tickets and errors (empty: all
  // done); rethrow_first() instead throws the first failure, as the write would have inline.
  std::map<std::size_t, std::exception_ptr> wait();
  void rethrow_first();

  // Seconds the caller's thread spent in png()/run()/wait(): what the writes still cost the
  // run's wall time once they overlap the rendering.
  double caller_seconds() const { return caller_s_; }

 private:
  void drain();

  std::size_t limit_;
  std::size_t pending_ = 0;
  std::size_t next_ticket_ = 0;
  double caller_s_ = 0.0;
  tbb::task_group group_;
  std::mutex mutex_;
  std::map<std::size_t, std::exception_ptr> failures_;
};

}  // namespace ccm::reports::detail
