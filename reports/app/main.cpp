// ccm-suite: a thin main; everything lives in the ccm_reports library (command_line.hpp).
#include <malloc.h>
#include <unistd.h>

#include <ccm/reports/command_line.hpp>
#include <iostream>

int main(int argc, char** argv) {
  // Keep freed memory for the next frame instead of handing it back to the system: measuring
  // a 400k-face frame allocates and frees some 100 MB, and faulting those pages in again took
  // a third of the validation time on the paravirtualised machines the nightly runs on
  // (docs/validators.md). 32 MB is glibc's largest mmap threshold; the peak is unchanged.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  const std::vector<std::string> args(argv, argv + argc);
  return ccm::reports::run_command_line(args, std::cout, std::cerr, ::isatty(STDERR_FILENO) == 1);
}
