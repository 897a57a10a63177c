#include "child_process_call.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

// AddressSanitizer reserves terabytes of shadow address space, so RLIMIT_AS cannot be used
// under it, and its reports (and UBSan's, built together with it) must reach the terminal.
#if defined(__SANITIZE_ADDRESS__)
#define CCM_CHILD_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CCM_CHILD_SANITIZED 1
#endif
#endif
#ifndef CCM_CHILD_SANITIZED
#define CCM_CHILD_SANITIZED 0
#endif

namespace ccm::detail {
namespace {

constexpr bool kSanitized = CCM_CHILD_SANITIZED != 0;
// The child's result goes out on this descriptor; every higher one is closed in the child.
constexpr int kResultFd = 3;
// Exit statuses of the child itself (no sanitizer uses them).
constexpr int kWorkThrew = 70;
constexpr int kWriteFailed = 71;
constexpr int kOutOfMemory = 72;  // even the work's own report of it could not be made
constexpr std::size_t kResultPipeBytes = 1 << 20;
// How much of the child's stderr is kept to quote its last line.
constexpr std::size_t kStderrTail = 4096;

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  ~Fd() { reset(); }
  int get() const { return fd_; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

struct Pipe {
  Fd read;
  Fd write;
};

Pipe make_pipe(const std::filesystem::path& file) {
  int fds[2];
  // Close-on-exec: a program another thread starts must not hold the write end open.
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw InputError(fmt::format("{}: cannot create a pipe for the importer: {}", file.string(),
                                 std::strerror(errno)));
  return {Fd(fds[0]), Fd(fds[1])};
}

bool write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// Pages mapped by this process, from /proc (no allocation: the child may be short of it).
std::uint64_t mapped_bytes() {
  const int fd = ::open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char text[128] = {};
  const ssize_t n = ::read(fd, text, sizeof text - 1);
  ::close(fd);
  if (n <= 0) return 0;
  return std::strtoull(text, nullptr, 10) * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

void limit_address_space(std::size_t memory_mib) {
  if (kSanitized || memory_mib == 0) return;
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) != 0) return;
  const rlim_t wanted = mapped_bytes() + (static_cast<rlim_t>(memory_mib) << 20);
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur <= wanted) return;
  limit.rlim_cur = limit.rlim_max == RLIM_INFINITY ? wanted : std::min(wanted, limit.rlim_max);
  ::setrlimit(RLIMIT_AS, &limit);
}

// Leaves the child with stdin, stdout, its stderr (the capture pipe when there is one) and
// the result pipe on kResultFd. Every other descriptor is closed so that the child holds no
// write end of a pipe another thread's child reports on (that reader would wait for this
// child's exit to see its end of file).
void keep_only_own_descriptors(int result_fd, int stderr_fd) {
  if (stderr_fd >= 0) ::dup2(stderr_fd, STDERR_FILENO);
  if (result_fd != kResultFd) ::dup2(result_fd, kResultFd);
  if (::close_range(kResultFd + 1, ~0U, 0) != 0)
    for (int fd = kResultFd + 1; fd < 4096; ++fd) ::close(fd);
}

[[noreturn]] void run_child(pid_t parent, int result_fd, int stderr_fd, const ChildLimits& limits,
                            const std::function<std::string()>& work) {
  // A crash must end the child by its signal, not run a handler inherited from the parent
  // (the suite's interrupt handler, a fuzzer's or a sanitizer's deadly-signal report).
  for (const int signal : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGINT, SIGTERM, SIGPIPE})
    std::signal(signal, SIG_DFL);
  // A child whose parent is gone (killed while waiting) must not run on.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(kWriteFailed);
  keep_only_own_descriptors(result_fd, stderr_fd);
  limit_address_space(limits.memory_mib);
  std::string bytes;
  try {
    bytes = work();
  } catch (const std::bad_alloc&) {
    ::_exit(kOutOfMemory);
  } catch (...) {
    ::_exit(kWorkThrew);
  }
  const std::uint64_t size = bytes.size();
  const bool sent = write_all(kResultFd, reinterpret_cast<const char*>(&size), sizeof size) &&
                    write_all(kResultFd, bytes.data(), bytes.size());
  // _exit: no exit handlers, static destructors or stdio flushes of the parent's state (nor
  // LeakSanitizer's exit check, which would count everything the parent owns).
  ::_exit(sent ? 0 : kWriteFailed);
}

int reap(pid_t child) {
  int status = 0;
  while (::waitpid(child, &status, 0) < 0)
    if (errno != EINTR) return 0;
  return status;
}

// The last non-empty line the child wrote to stderr (glibc's "munmap_chunk(): invalid
// pointer", "terminate called after throwing ..."), as "; it said: ...".
std::string last_words(const std::string& stderr_tail) {
  std::size_t end = stderr_tail.find_last_not_of(" \t\r\n");
  if (end == std::string::npos) return {};
  const std::size_t begin = stderr_tail.find_last_of('\n', end);
  std::string line = stderr_tail.substr(begin == std::string::npos ? 0 : begin + 1,
                                        end + 1 - (begin == std::string::npos ? 0 : begin + 1));
  line.erase(0, line.find_first_not_of(" \t"));
  constexpr std::size_t kMaxLine = 200;
  if (line.size() > kMaxLine) line = line.substr(0, kMaxLine) + "...";
  return "; it said: " + line;
}

std::string describe_signal(int signal) {
  const char* name = ::sigdescr_np(signal);
  return name ? fmt::format("signal {} ({})", signal, name) : fmt::format("signal {}", signal);
}

// Reads the child's result and stderr until both close or the time limit passes.
struct ChildOutput {
  std::string result;
  std::string stderr_tail;
  bool timed_out = false;
};

ChildOutput read_child_output(int result_fd, int stderr_fd, double time_s) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(time_s));
  ChildOutput out;
  bool result_open = true;
  bool stderr_open = stderr_fd >= 0;
  while (result_open || stderr_open) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      out.timed_out = true;
      return out;
    }
    pollfd fds[2];
    nfds_t count = 0;
    if (result_open) fds[count++] = {result_fd, POLLIN, 0};
    if (stderr_open) fds[count++] = {stderr_fd, POLLIN, 0};
    const int ready = ::poll(fds, count, static_cast<int>(std::min<long long>(left, INT_MAX)));
    if (ready < 0 && errno != EINTR) {
      out.timed_out = true;  // cannot wait any more: treated as no result in time
      return out;
    }
    for (nfds_t i = 0; ready > 0 && i < count; ++i) {
      if (fds[i].revents == 0) continue;
      const bool is_result = fds[i].fd == result_fd;
      // Read straight onto the end of what arrived, a pipe's worth at a time.
      std::string& into = is_result ? out.result : out.stderr_tail;
      const std::size_t had = into.size();
      const std::size_t chunk = is_result ? kResultPipeBytes : kStderrTail;
      into.resize(had + chunk);
      const ssize_t n = ::read(fds[i].fd, into.data() + had, chunk);
      into.resize(had + static_cast<std::size_t>(std::max<ssize_t>(n, 0)));
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n <= 0) {
        (is_result ? result_open : stderr_open) = false;
        continue;
      }
      if (!is_result && into.size() > 2 * kStderrTail) into.erase(0, into.size() - kStderrTail);
    }
  }
  return out;
}

}  // namespace

std::string call_in_child_process(const std::filesystem::path& file, const ChildLimits& limits,
                                  const std::function<std::string()>& work) {
  const std::string source = file.string();
  Pipe result = make_pipe(file);
  // A scene is about a megabyte (a clip is frames x bones matrices): a 1 MiB pipe (Linux's
  // default largest) moves it in one or two reads instead of one per 64 KiB, each of which
  // waits for the child to be scheduled again. Best effort.
  ::fcntl(result.write.get(), F_SETPIPE_SZ, static_cast<int>(kResultPipeBytes));
  Pipe errors;
  if (!kSanitized) errors = make_pipe(file);
  const pid_t parent = ::getpid();
  const pid_t child = ::fork();
  if (child < 0) return work();
  if (child == 0) run_child(parent, result.write.get(), errors.write.get(), limits, work);
  result.write.reset();
  errors.write.reset();

  ChildOutput out;
  try {
    out = read_child_output(result.read.get(), errors.read.get(), limits.time_s);
  } catch (...) {
    // This process could not take the result (out of memory itself): no child outlives it.
    ::kill(child, SIGKILL);
    reap(child);
    throw;
  }
  if (out.timed_out) {
    ::kill(child, SIGKILL);
    reap(child);
    throw InputError(
        fmt::format("{}: the importer did not finish this file within {} s (its "
                    "child process was killed)",
                    source, limits.time_s));
  }
  const int status = reap(child);
  if (WIFSIGNALED(status))
    throw InputError(fmt::format("{}: the importer died on this file: {}{}", source,
                                 describe_signal(WTERMSIG(status)), last_words(out.stderr_tail)));
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code == kOutOfMemory)
    throw InputError(
        fmt::format("{}: the importer ran out of memory on this file (limit: {} MiB "
                    "more than the process had)",
                    source, limits.memory_mib));
  if (code != 0) {
    if (kSanitized && code != kWorkThrew && code != kWriteFailed)
      throw LogicError(
          fmt::format("{}: the importer's child process exited with status {} and "
                      "no result: a sanitizer finding in it (its report is above)",
                      source, code));
    throw InputError(
        fmt::format("{}: the importer exited on this file with status {} and no "
                    "result{}",
                    source, code, last_words(out.stderr_tail)));
  }
  std::uint64_t size = 0;
  if (out.result.size() >= sizeof size) std::memcpy(&size, out.result.data(), sizeof size);
  if (out.result.size() < sizeof size || out.result.size() - sizeof size != size)
    throw InputError(
        fmt::format("{}: the importer's child process ended before sending its "
                    "whole result ({} bytes)",
                    source, out.result.size()));
  out.result.erase(0, sizeof size);
  return std::move(out.result);
}

}  // namespace ccm::detail
