// The run's progress on stderr: on a terminal a redrawn bar, which a long reference solve keeps
// alive with activity() between steps; in CI logs plain lines, one per step and nothing for
// activity, so logs stay as they were.
#include <gtest/gtest.h>

#include <ccm/reports/progress.hpp>
#include <sstream>

namespace ccm::reports {
namespace {

TEST(Progress, ActivityRedrawsTheBarOnATerminalAndNothingInLogs) {
  std::ostringstream terminal;
  Progress bar(terminal, ProgressStyle::kBar);
  bar.begin(4);
  bar.step("cylinder/bend/lbs frame 1/2 deform");
  bar.activity("cylinder/bend reference: solving 16 frames, 3 s (budget 120 s)");
  const std::string drawn = terminal.str();
  const std::size_t at = drawn.rfind('\r');
  ASSERT_NE(at, std::string::npos);
  // The last redraw: the same fraction as the last step (1 of 4), the activity's label.
  const std::string last = drawn.substr(at);
  EXPECT_NE(last.find(" 25% "), std::string::npos) << last;
  EXPECT_NE(last.find("solving 16 frames, 3 s (budget 120 s)"), std::string::npos) << last;
  EXPECT_EQ(drawn.find('\n'), std::string::npos);  // redrawn in place
  bar.step("next");
  EXPECT_NE(terminal.str().substr(terminal.str().rfind('\r')).find(" 50% "), std::string::npos);

  for (const ProgressStyle style : {ProgressStyle::kLines, ProgressStyle::kQuiet}) {
    std::ostringstream log;
    Progress lines(log, style);
    lines.begin(2);
    lines.activity("cylinder/bend reference: solving 16 frames, 3 s (budget 120 s)");
    EXPECT_EQ(log.str(), "");
    lines.step("cylinder/bend frame 1/2 reference");
    EXPECT_EQ(log.str().find("solving"), std::string::npos);
  }
}

}  // namespace
}  // namespace ccm::reports
