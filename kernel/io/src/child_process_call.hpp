#pragma once
// Private to the kernel's IO. Runs a piece of work that calls a third-party parser (Assimp)
// in a forked child process, so that a crash, an abort, memory exhaustion or a hang inside
// the parser ends the child, not the suite: the child sends the work's bytes back over a pipe
// and exits; a child that dies first becomes an InputError naming the file and what happened.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>

namespace ccm::detail {

struct ChildLimits {
  // Address space the child may map beyond what the process had mapped when it forked (not
  // applied under AddressSanitizer, whose shadow memory makes any address-space limit fail
  // every allocation).
  std::size_t memory_mib = 8192;
  double time_s = 120.0;  // wall clock; then the child is killed
};

// Returns what `work` returned, computed in a child process. `work` must report its own
// errors in the bytes it returns: an exception escaping it ends the child with no result
// (an InputError here). Throws InputError naming `file` when the child is killed by a signal
// ("the importer died on this file: signal 6 (Aborted)", with the last line it wrote to
// stderr), exceeds the time limit, or exits without a complete result. In builds with a
// sanitizer the child's stderr is not captured and a child that exits with a non-zero status
// (a sanitizer finding inside it) is a LogicError, so that the finding fails the run. When
// fork itself fails, `work` runs in this process (isolation is lost, the import is not).
std::string call_in_child_process(const std::filesystem::path& file, const ChildLimits& limits,
                                  const std::function<std::string()>& work);

}  // namespace ccm::detail
