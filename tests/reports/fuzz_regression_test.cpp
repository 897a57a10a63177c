// Inputs found by fuzz/fuzz_scenario.cpp (docs/fuzzing.md), kept as regression tests: each
// must be rejected with a ScenarioError naming the source, line and column, never crash.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <ccm/reports/scenario.hpp>
#include <string>

namespace ccm::reports {
namespace {

using ::testing::HasSubstr;

std::string rejection(std::string_view text) {
  try {
    parse_scenario(text, "fuzz.toml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "accepted";
}

// "[=": a table header whose key starts with '='. toml++'s parse_key asserts that a key
// starts with a key character (an abort in a build with assertions, undefined behaviour
// through __builtin_assume in a clang release build); Debian's library reports the error.
TEST(FuzzRegression, TableHeaderStartingWithEqualsIsASyntaxError) {
  const std::string message = rejection("[=");
  EXPECT_THAT(message, HasSubstr("fuzz.toml:1:2"));
  EXPECT_THAT(message, HasSubstr("key"));
}

}  // namespace
}  // namespace ccm::reports
