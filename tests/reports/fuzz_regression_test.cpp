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

// toml++ 3.3.0 tests non-ASCII characters for whitespace through a table that reaches
// __builtin_unreachable for most of U+00A1..U+0499 and other ranges (marzer/tomlplusplus#295):
// scenario.cpp refuses such characters where toml++ would test them, naming line and column.
TEST(FuzzRegression, NonAsciiBareValueIsRefusedBeforeToml) {
  // The fuzzer's input, reduced: U+0287 where a value should start.
  const std::string message = rejection("name = \xca\x87\n");
  EXPECT_THAT(message, HasSubstr("fuzz.toml:1:8: a non-ASCII character outside a string"));
}

// A quote inside a value does not open a string: toml++ reads "1'" on as one value.
TEST(FuzzRegression, NonAsciiAfterAQuoteInsideAValueIsRefusedBeforeToml) {
  EXPECT_THAT(rejection("e=1'\xd1\x80"),
              HasSubstr("fuzz.toml:1:5: a non-ASCII character outside a string"));
}

// '.' opens a dotted key's next part, but inside a value ("0.") it is part of the number.
TEST(FuzzRegression, NonAsciiAfterAQuoteInANumberIsRefusedBeforeToml) {
  EXPECT_THAT(rejection("s=0.'\xef\xbb\xbd"),
              HasSubstr("fuzz.toml:1:6: a non-ASCII character outside a string"));
  // A quoted part of a dotted key is still a string (and a key).
  EXPECT_THAT(rejection("a.'\xd0\x96' = 1\n"),
              HasSubstr("fuzz.toml:1:4: a non-ASCII character in a key"));
}

// A second '=' inside a value opens no string either: toml++ reads "8='" on as one value.
TEST(FuzzRegression, NonAsciiAfterASecondEqualsIsRefusedBeforeToml) {
  EXPECT_THAT(rejection("i=8='\xef\xb3\xbf"),
              HasSubstr("fuzz.toml:1:6: a non-ASCII character outside a string"));
}

TEST(FuzzRegression, NonAsciiQuotedKeyIsRefusedBeforeToml) {
  EXPECT_THAT(rejection("name = \"x\"\n[tolerances.\"\xd0\x96\"]\nabs = 1.0\n"),
              HasSubstr("fuzz.toml:2:14: a non-ASCII character in a key"));
  EXPECT_THAT(rejection("bend = { \"\xc2\xa7\" = 1 }\n"),
              HasSubstr("fuzz.toml:1:11: a non-ASCII character in a key"));
}

TEST(FuzzRegression, NonAsciiAfterLineEndingBackslashIsRefusedBeforeToml) {
  // tomlplusplus#190: a line-ending backslash in a multi-line string, then U+00A7.
  EXPECT_THAT(rejection("name = \"\"\"\\\n\xc2\xa7\"\"\"\n"),
              HasSubstr("fuzz.toml:2:1: a non-ASCII character right after a backslash"));
}

// The guard must not refuse what toml++ reads safely: any character in comments and in
// string values (basic, literal, multi-line), here Cyrillic, the section sign and an em
// dash, all in the ranges that break the whitespace test.
TEST(FuzzRegression, NonAsciiInCommentsAndStringValuesIsAccepted) {
  const std::string cyrillic = "\xd0\x9f\xd0\xbb\xd0\xb5\xd1\x87\xd0\xbe";
  const std::string section = "\xc2\xa7";
  const std::string text = "# " + cyrillic + " \xe2\x80\x94 " + section + "\n" + "name = \"" +
                           cyrillic + "\"  # " + section + "\n" +
                           "methods = [\"lbs\"]\n"
                           "[[scene]]\n"
                           "kind = \"rig\"\n"
                           "name = '''" +
                           section + "'''\n" + "path = \"" + cyrillic + ".glb\"\n" +
                           "joints = [\"" + cyrillic + "\", '" + section + "']\n";
  const Scenario scenario = parse_scenario(text, "fuzz.toml");
  EXPECT_EQ(scenario.name, cyrillic);
  ASSERT_EQ(scenario.scenes.size(), 1u);
  EXPECT_EQ(scenario.scenes[0].name, section);
  EXPECT_EQ(scenario.scenes[0].rig_path.filename().string(), cyrillic + ".glb");
  EXPECT_EQ(scenario.scenes[0].rig_joints, (std::vector<std::string>{cyrillic, section}));
}

}  // namespace
}  // namespace ccm::reports
