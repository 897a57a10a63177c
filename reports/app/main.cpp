// ccm-suite: a thin main; everything lives in the ccm_reports library (command_line.hpp).
#include <unistd.h>

#include <ccm/reports/command_line.hpp>
#include <iostream>

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv, argv + argc);
  return ccm::reports::run_command_line(args, std::cout, std::cerr, ::isatty(STDERR_FILENO) == 1);
}
