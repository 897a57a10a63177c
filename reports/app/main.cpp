// ccm-suite: a thin main; everything lives in the ccm_reports library (command_line.hpp).
#include <malloc.h>
#include <unistd.h>

#include <ccm/reports/command_line.hpp>
#include <iostream>

int main(int argc, char** argv) {
  // Keep freed memory for the next frame instead of handing it back to the system: measuring
  // a fine mesh's frame allocates and frees large blocks, and faulting those pages in again
  // is dear on the paravirtualised machines the nightly runs on (docs/bench.md has the
  // figures). 32 MB is glibc's largest mmap threshold; the peak is unchanged.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  const std::vector<std::string> args(argv, argv + argc);
  return ccm::reports::run_command_line(args, std::cout, std::cerr, ::isatty(STDERR_FILENO) == 1);
}
