#include "mesh_file_scan.hpp"

#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace ccm::detail::mesh_scan {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& path, const std::string& problem) {
  throw MeshError(fmt::format("{}: {}", path.string(), problem));
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.emplace_back(line.substr(start, i - start));
  }
  return out;
}

std::optional<std::uint64_t> parse_count(std::string_view token) {
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

bool non_finite_number(const std::string& token) {
  const char* begin = token.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  return end != begin && !std::isfinite(value);
}

std::uint64_t times(std::uint64_t a, std::uint64_t b) {
  std::uint64_t out = 0;
  return __builtin_mul_overflow(a, b, &out) ? UINT64_MAX : out;
}
std::uint64_t plus(std::uint64_t a, std::uint64_t b) {
  std::uint64_t out = 0;
  return __builtin_add_overflow(a, b, &out) ? UINT64_MAX : out;
}

void require_room(const fs::path& path, const std::string& declared, std::uint64_t needed,
                  std::uint64_t available) {
  if (needed <= available) return;
  fail(path, fmt::format("the header declares {} but the file has only {} bytes for them (at "
                         "least {} needed): truncated or corrupt",
                         declared, available, needed));
}

bool Lines::next(std::string& line) {
  if (!std::getline(in_, line)) return false;
  ++number_;
  if (comment_) line = line.substr(0, line.find(comment_));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return true;
}

bool Lines::next_content(std::string& line) {
  while (next(line))
    // The whitespace split() uses: a line of "\v" or "\f" alone has no token (found by
    // fuzz_mesh_io: a token-less "content" line made check_off read tokens.front()).
    if (line.find_first_not_of(" \t\r\v\f\n") != std::string::npos) return true;
  return false;
}

void reject_non_finite_tokens(const fs::path& path, Lines& lines) {
  std::string line;
  while (lines.next(line))
    for (const std::string& token : split(line))
      if (non_finite_number(token))
        fail(path, fmt::format("line {}: '{}' is not a finite number", lines.number(), token));
}

std::uint64_t offset_of(std::istream& in, std::uint64_t size) {
  const auto at = in.tellg();
  return at < 0 ? size : static_cast<std::uint64_t>(at);
}

}  // namespace ccm::detail::mesh_scan
