#include "toml_text_check.hpp"

#include <fmt/format.h>

#include <ccm/reports/scenario.hpp>
#include <vector>

namespace ccm::reports::detail {
namespace {

bool non_ascii(char c) {
  return static_cast<unsigned char>(c) >= 0x80;
}

// Just enough of TOML's structure to tell keys from values: a key starts a line (outside
// arrays), follows '{' or ',' in an inline table, or sits in a [table] header; a value
// follows '=' and fills arrays. Where this is unsure it errs towards "key" (stricter).
class Scanner {
 public:
  Scanner(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  void run() {
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') advance();
        continue;
      }
      // A quote opens a string only where a token starts: toml++ reads "1'x" as one
      // (bad) value, testing every character of it.
      if ((c == '"' || c == '\'') && token_start()) {
        string(c);
        previous_ = c;
        continue;
      }
      if (non_ascii(c)) fail("a non-ASCII character outside a string or comment");
      // A second '=' in a value ("i=8='x") is part of a bad value, and opens no string.
      const bool in_value = c == '=' && !want_key_;
      structure(c);
      previous_ = in_value ? 'x' : c;
      advance();
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ScenarioError(fmt::format(
        "{}:{}:{}: {} (toml++ 3.3 cannot read it safely; in a string value, or as a \\u "
        "escape, any character is fine)",
        source_, line_, column_, what));
  }

  void advance() {
    if (text_[i_] == '\n') {
      ++line_;
      column_ = 1;
    } else if ((static_cast<unsigned char>(text_[i_]) & 0xC0) != 0x80) {
      ++column_;  // columns count characters, as toml++'s do
    }
    ++i_;
  }
  bool at(std::string_view s) const { return text_.substr(i_, s.size()) == s; }

  // '.' separates the parts of a dotted key, but in a value it is part of a number.
  bool token_start() const {
    if (previous_ == '.') return want_key_ || header_;
    return std::string_view(" \t\r\n=[{,").find(previous_) != std::string_view::npos;
  }
  bool in_array() const { return !nesting_.empty() && nesting_.back() == '['; }
  bool in_inline_table() const { return !nesting_.empty() && nesting_.back() == '{'; }

  void structure(char c) {
    switch (c) {
      case '\n':
        if (nesting_.empty()) want_key_ = true;
        break;
      case '=':
        want_key_ = false;
        break;
      case '[':
        if (nesting_.empty() && want_key_)
          header_ = true;
        else if (!header_)
          nesting_.push_back('[');
        break;
      case ']':
        if (header_) {
          if (!at("]]")) header_ = false;
        } else if (in_array()) {
          nesting_.pop_back();
        }
        break;
      case '{':
        nesting_.push_back('{');
        want_key_ = true;
        break;
      case '}':
        if (in_inline_table()) nesting_.pop_back();
        want_key_ = false;
        break;
      case ',':
        want_key_ = in_inline_table();
        break;
      default:
        break;
    }
  }

  // One string from its opening quote; in a key, every character must be ASCII.
  void string(char quote) {
    const bool key = header_ || want_key_;
    const std::string triple(3, quote);
    const bool multi_line = at(triple);
    for (int k = 0; k < (multi_line ? 3 : 1); ++k) advance();
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (multi_line ? at(triple) : c == quote) {
        for (int k = 0; k < (multi_line ? 3 : 1); ++k) advance();
        // Up to two more quotes belong to a multi-line string's content.
        for (int k = 0; multi_line && k < 2 && i_ < text_.size() && text_[i_] == quote; ++k)
          advance();
        return;
      }
      if (!multi_line && c == '\n') return;  // unterminated: toml++ reports it
      if (key && non_ascii(c)) fail("a non-ASCII character in a key");
      if (c == '\\' && quote == '"') {
        advance();
        // toml++ tests what follows a backslash (and, for a line-ending backslash, every
        // character up to the next non-blank one) for whitespace.
        const std::size_t escaped = i_;
        while (i_ < text_.size() &&
               (text_[i_] == ' ' || text_[i_] == '\t' || text_[i_] == '\r' || text_[i_] == '\n'))
          advance();
        if (i_ < text_.size() && non_ascii(text_[i_]))
          fail("a non-ASCII character right after a backslash");
        // An escaped character (\" is content); after a line-ending backslash the next
        // character is an ordinary one (it may close the string).
        if (i_ == escaped && i_ < text_.size()) advance();
        continue;
      }
      advance();
    }
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t i_ = 0;
  std::size_t line_ = 1, column_ = 1;
  std::vector<char> nesting_;  // '[' arrays and '{' inline tables of the current value
  char previous_ = '\n';       // the last character outside strings and comments
  bool want_key_ = true;
  bool header_ = false;
};

}  // namespace

void check_toml_characters(std::string_view text, const std::string& source) {
  Scanner(text, source).run();
}

}  // namespace ccm::reports::detail
