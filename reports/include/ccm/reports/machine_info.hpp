#pragma once
// What a report records about where it ran: cores, threads, compiler, OS and the versions
// of the libraries the suite links, so figures from two machines are never mixed silently.
#include <ccm/reports/report.hpp>

namespace ccm::reports {

MachineInfo describe_machine(int threads);
std::string suite_version();
std::string git_revision();   // `git describe` at configure time
std::string utc_timestamp();  // ISO 8601, seconds

}  // namespace ccm::reports
