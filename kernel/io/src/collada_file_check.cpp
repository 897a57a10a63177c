#include "collada_file_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <ccm/core/errors.hpp>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::detail {
namespace {

namespace fs = std::filesystem;

bool space(char c) {
  return std::isspace(static_cast<unsigned char>(c)) != 0;
}

std::size_t line_of(std::string_view text, std::size_t at) {
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + at, '\n'));
}

// The value of attribute `name` in the tag text `tag` ("<float_array id=... count="3">").
std::string_view attribute(std::string_view tag, std::string_view name) {
  for (std::size_t at = tag.find(name); at != std::string_view::npos; at = tag.find(name, at + 1)) {
    if (at == 0 || !space(tag[at - 1])) continue;
    std::size_t i = at + name.size();
    while (i < tag.size() && space(tag[i])) ++i;
    if (i >= tag.size() || tag[i] != '=') continue;
    ++i;
    while (i < tag.size() && space(tag[i])) ++i;
    if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) continue;
    const std::size_t end = tag.find(tag[i], i + 1);
    if (end == std::string_view::npos) return {};
    return tag.substr(i + 1, end - i - 1);
  }
  return {};
}

// An unsigned attribute; `fallback` when absent, nullopt when not a number.
std::optional<std::uint64_t> unsigned_attribute(std::string_view tag, std::string_view name,
                                                std::uint64_t fallback) {
  const std::string_view text = attribute(tag, name);
  if (text.empty()) return fallback;
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

struct Accessor {
  std::size_t at;
  std::string source;
  std::uint64_t count, stride, offset;
};

// The tokens of the first <name>...</name> inside text[from, to), summed (sum) and counted.
struct ListStats {
  std::uint64_t count = 0, sum = 0;
};
ListStats list_stats(std::string_view block, std::string_view name) {
  ListStats stats;
  std::string open(1, '<');  // (not "<" + name + ">": GCC 12 gives a false -Wrestrict)
  open.append(name);
  open.push_back('>');
  const std::size_t start = block.find(open);
  if (start == std::string_view::npos) return stats;
  const std::size_t end = block.find('<', start + open.size());
  const std::string_view content =
      block.substr(start + open.size(),
                   (end == std::string_view::npos ? block.size() : end) - start - open.size());
  std::size_t i = 0;
  while (i < content.size()) {
    while (i < content.size() && space(content[i])) ++i;
    const std::size_t token = i;
    while (i < content.size() && !space(content[i])) ++i;
    if (i == token) break;
    ++stats.count;
    std::uint64_t value = 0;
    std::from_chars(content.data() + token, content.data() + i, value);
    stats.sum = value > UINT64_MAX - stats.sum ? UINT64_MAX : stats.sum + value;
  }
  return stats;
}

// <vertex_weights count="N">: N influence counts in <vcount>, and as many (joint, weight)
// index tuples in <v> as they add up to. Assimp 5.2 trusts all three: count="09" over 18
// vertices made it follow a pointer made of text (a SEGV, found by fuzz_rig_import).
template <typename Fail>
void check_vertex_weights(std::string_view text, std::size_t at, std::size_t tag_end,
                          const Fail& fail) {
  const auto count = unsigned_attribute(text.substr(at, tag_end - at), "count", 0);
  if (!count) fail(at, "<vertex_weights> has a count that is not a non-negative integer");
  const std::size_t end = text.find("</vertex_weights", tag_end);
  const std::string_view block =
      text.substr(tag_end, (end == std::string_view::npos ? text.size() : end) - tag_end);
  std::uint64_t inputs = 0;
  for (std::size_t i = block.find("<input"); i != std::string_view::npos;
       i = block.find("<input", i + 1))
    ++inputs;
  const ListStats vcount = list_stats(block, "vcount");
  const ListStats v = list_stats(block, "v");
  if (vcount.count != *count)
    fail(at, fmt::format("<vertex_weights count=\"{}\"> has {} entries in <vcount>", *count,
                         vcount.count));
  std::uint64_t needed = 0;
  if (__builtin_mul_overflow(vcount.sum, inputs, &needed) || needed != v.count)
    fail(at, fmt::format("<vertex_weights>: <vcount> adds up to {} influences of {} inputs, "
                         "<v> holds {} indices",
                         vcount.sum, inputs, v.count));
}

}  // namespace

void check_collada_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".dae") return;
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // the importer reports it
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto fail = [&](std::size_t at, const std::string& problem) {
    throw InputError(fmt::format("{}: line {}: {}", path.string(), line_of(text, at), problem));
  };

  static constexpr std::array<std::string_view, 7> kArrays{
      "float_array", "int_array",    "Name_array", "IDREF_array",
      "bool_array",  "SIDREF_array", "token_array"};
  static constexpr std::array<std::string_view, 4> kIndexLists{"p", "v", "vcount", "h"};
  std::map<std::string, std::uint64_t, std::less<>> array_counts;  // by id
  std::vector<Accessor> accessors;
  for (std::size_t at = text.find('<'); at != std::string::npos; at = text.find('<', at + 1)) {
    if (text.compare(at, 4, "<!--") == 0) {
      at = text.find("-->", at);
      if (at == std::string::npos) break;
      continue;
    }
    std::size_t name_end = at + 1;
    while (name_end < text.size() && !space(text[name_end]) && text[name_end] != '>' &&
           text[name_end] != '/')
      ++name_end;
    const std::string_view name(text.data() + at + 1, name_end - at - 1);
    const bool array = std::find(kArrays.begin(), kArrays.end(), name) != kArrays.end();
    const bool index_list =
        std::find(kIndexLists.begin(), kIndexLists.end(), name) != kIndexLists.end();
    if (!array && !index_list && name != "accessor" && name != "vertex_weights") continue;
    const std::size_t tag_end = text.find('>', name_end);
    if (tag_end == std::string::npos) break;  // truncated: the importer reports it
    const std::string_view tag(text.data() + at, tag_end - at);
    if (name == "vertex_weights") {
      check_vertex_weights(text, at, tag_end, fail);
      continue;
    }
    if (name == "accessor") {
      const auto count = unsigned_attribute(tag, "count", 0);
      const auto stride = unsigned_attribute(tag, "stride", 1);
      const auto offset = unsigned_attribute(tag, "offset", 0);
      if (!count || !stride || !offset)
        fail(at, "<accessor> has a count, stride or offset that is not a non-negative integer");
      std::string_view source = attribute(tag, "source");
      if (!source.empty() && source.front() == '#') source.remove_prefix(1);
      accessors.push_back({at, std::string(source), *count, *stride, *offset});
      continue;
    }
    if (text[tag_end - 1] == '/') continue;  // <p/>: empty
    const std::size_t content_end = text.find('<', tag_end);
    const std::string_view content(
        text.data() + tag_end + 1,
        (content_end == std::string::npos ? text.size() : content_end) - tag_end - 1);
    std::uint64_t tokens = 0;
    for (std::size_t i = 0; i < content.size();) {
      while (i < content.size() && space(content[i])) ++i;
      const std::size_t start = i;
      while (i < content.size() && !space(content[i])) ++i;
      if (i == start) break;
      ++tokens;
      if (index_list) {
        // <v> pairs a joint with a weight, and joint -1 is the bind shape; the others are
        // unsigned.
        const std::string_view token = content.substr(start, i - start);
        std::int64_t value = 0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size() ||
            value < (name == "v" ? -1 : 0))
          fail(tag_end + 1 + start,
               fmt::format("<{}> index list holds '{}', not {}", name, token,
                           name == "v" ? "an index or -1" : "an unsigned integer"));
      }
    }
    if (array) {
      const std::string_view declared = attribute(tag, "count");
      std::uint64_t count = 0;
      const auto [end, error] =
          std::from_chars(declared.data(), declared.data() + declared.size(), count);
      if (declared.empty() || error != std::errc() || end != declared.data() + declared.size())
        fail(at, fmt::format("<{}> has count=\"{}\", not a non-negative integer", name, declared));
      if (count > tokens)
        fail(at, fmt::format("<{}> declares {} values but holds {}", name, count, tokens));
      array_counts[std::string(attribute(tag, "id"))] = count;
    }
  }
  // Assimp reads an accessor's elements without checking them against its array (an
  // ai_assert, which aborts the process, in 5.2's Collada loader): they must fit.
  for (const Accessor& a : accessors) {
    const auto it = array_counts.find(a.source);
    if (it == array_counts.end()) continue;  // another kind of source: the importer's to judge
    std::uint64_t needed = 0;
    if (__builtin_mul_overflow(a.count, a.stride, &needed) ||
        __builtin_add_overflow(needed, a.offset, &needed) || needed > it->second)
      fail(a.at, fmt::format("<accessor> of '{}' reads {} x {} values from offset {}, but the "
                             "array has {}",
                             a.source, a.count, a.stride, a.offset, it->second));
  }
}

}  // namespace ccm::detail
