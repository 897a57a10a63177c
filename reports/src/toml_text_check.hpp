#pragma once
// A guard in front of toml++ 3.3.0 (Debian 12's): its whitespace test on a non-ASCII
// character reaches __builtin_unreachable for most code points of U+00A1..U+0499,
// U+1482..U+187B, U+1C76..U+206F, U+2F0E..U+3307 and U+FB46..U+FF3F (Latin-1, Greek,
// Cyrillic, dashes and quotes, kana, ...): undefined behaviour, found by fuzz_scenario and
// reported upstream as marzer/tomlplusplus#295. It runs that test wherever whitespace may
// follow (between tokens), on every character of a key (quoted keys included) and after a
// backslash in a basic string; string values and comments never reach it.
#include <string>
#include <string_view>

namespace ccm::reports::detail {

// Throws ScenarioError "source:line:column: ..." at the first non-ASCII character outside a
// comment or a string value, or right after a backslash in a basic string. Everything else
// (ASCII, or any character inside comments and string values) is left to toml++.
void check_toml_characters(std::string_view text, const std::string& source);

}  // namespace ccm::reports::detail
