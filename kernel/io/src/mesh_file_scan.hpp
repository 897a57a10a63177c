#pragma once
// Private to the kernel: what the per-format checks of mesh files (mesh_file_check.cpp,
// ply_file_check.cpp) share: refusing a file with a message naming it, splitting lines into
// tokens, reading counts, and counting that never wraps round.
#include <cstdint>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::detail::mesh_scan {

// Throws MeshError "<path>: <problem>".
[[noreturn]] void fail(const std::filesystem::path& path, const std::string& problem);

// The whitespace-separated tokens of a line.
std::vector<std::string> split(std::string_view line);

// A non-negative integer that is the whole token; nullopt otherwise.
std::optional<std::uint64_t> parse_count(std::string_view token);

// A token a reader would take for a number that is not finite: "nan", "inf", "-Infinity", or
// digits that overflow a double ("1e999"). Tokens that are no number at all are the reader's.
bool non_finite_number(const std::string& token);

// Saturating, so that absurd counts compare as absurd instead of wrapping round.
std::uint64_t times(std::uint64_t a, std::uint64_t b);
std::uint64_t plus(std::uint64_t a, std::uint64_t b);

// Fails unless `needed` bytes fit in the `available` ones the file has for what the header
// `declared`.
void require_room(const std::filesystem::path& path, const std::string& declared,
                  std::uint64_t needed, std::uint64_t available);

// Lines of a text file, numbered from 1, with '\r' and everything after `comment` removed.
class Lines {
 public:
  Lines(std::istream& in, char comment) : in_(in), comment_(comment) {}
  bool next(std::string& line);
  // The next line with something on it.
  bool next_content(std::string& line);
  std::uint64_t number() const { return number_; }

 private:
  std::istream& in_;
  char comment_;
  std::uint64_t number_ = 0;
};

// Fails at the first non-finite number in the rest of the lines.
void reject_non_finite_tokens(const std::filesystem::path& path, Lines& lines);

// Where the stream is, or `size` when it cannot tell (at the end).
std::uint64_t offset_of(std::istream& in, std::uint64_t size);

}  // namespace ccm::detail::mesh_scan
