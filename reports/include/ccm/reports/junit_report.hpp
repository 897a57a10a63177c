#pragma once
// junit.xml for CI dashboards: one test suite per scene, one test case per scene x method x
// check (a failed check is a <failure>, a check without data is <skipped>).
#include <ccm/reports/report.hpp>
#include <string>

namespace ccm::reports {

std::string render_junit_xml(const Report& report);

}  // namespace ccm::reports
