// check_mesh_file's PLY checks: the header's counts against the file's size, and a walk of
// the file with OpenMesh's own stream operations for what its reader cannot survive.
#include "ply_file_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_file_scan.hpp"

namespace ccm::detail {
namespace {

namespace fs = std::filesystem;
using namespace mesh_scan;

std::uint64_t ply_type_size(const std::string& type) {
  static const std::array<std::pair<std::string_view, std::uint64_t>, 16> sizes{{
      {"char", 1},
      {"uchar", 1},
      {"int8", 1},
      {"uint8", 1},
      {"short", 2},
      {"ushort", 2},
      {"int16", 2},
      {"uint16", 2},
      {"int", 4},
      {"uint", 4},
      {"int32", 4},
      {"uint32", 4},
      {"float", 4},
      {"float32", 4},
      {"double", 8},
      {"float64", 8},
  }};
  for (const auto& [name, bytes] : sizes)
    if (name == type) return bytes;
  return 1;  // an unknown type is the reader's to refuse
}

// OpenMesh 9's PLY reader (_PLYReader_) parses with >> and checks little of the stream
// state: its header loop runs until a token is "end_header" and stops early only on badbit,
// so a header whose tokens run out or stop parsing (a "format" without a version, a list
// property short of its three words, which then eats "end_header") loops for ever, and a
// property before any element indexes an empty list; its ASCII body loop reads a face's
// vertex count, then that many indices, pushing one per iteration even after the stream
// has failed, so a count that overflows (read as 4294967295) exhausts memory. Found by
// fuzz/fuzz_mesh_io.cpp. These walk the file with the same stream operations and refuse
// such files before OpenMesh sees them.
struct PlyProperty {
  std::string name, type;
  bool list = false;
};
struct PlyElement {
  std::string name;
  unsigned count = 0;
  std::vector<PlyProperty> properties;
};

bool ply_float_type(const std::string& type) {
  return type == "float" || type == "float32" || type == "double" || type == "float64";
}

// The header as OpenMesh reads it; nullopt when OpenMesh refuses the format line itself.
std::optional<std::vector<PlyElement>> check_ply_header_tokens(std::istream& in,
                                                               const fs::path& path, bool& ascii) {
  std::string line, keyword, word;
  std::getline(in, line);  // "ply", checked by the caller
  float version = 0.0f;
  in >> keyword >> word >> version;
  if (!in) fail(path, "the PLY header does not start with 'format <ascii|binary_...> <version>'");
  if (word != "ascii" && word != "binary_little_endian" && word != "binary_big_endian")
    return std::nullopt;
  ascii = word == "ascii";
  std::vector<PlyElement> elements;
  for (in >> keyword; keyword != "end_header"; in >> keyword) {
    if (!in)
      fail(path,
           "the PLY header ends, or stops being readable, before its end_header (a line short "
           "of its words, or a count that is not a number)");
    if (keyword == "comment") {
      std::getline(in, line);
    } else if (keyword == "element") {
      PlyElement e;
      in >> e.name >> e.count;
      elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (elements.empty()) fail(path, "the PLY header has a property before any element");
      PlyProperty p;
      in >> p.type;
      if (p.type == "list") {
        p.list = true;
        in >> word >> p.type;
      }
      in >> p.name;
      elements.back().properties.push_back(std::move(p));
    }
    keyword.clear();
  }
  return elements;
}

// The ASCII body up to the faces, read value by value as _PLYReader_::read_ascii does.
void check_ply_ascii_body(std::istream& in, const fs::path& path,
                          const std::vector<PlyElement>& elements, std::uint64_t size) {
  const auto failed = [&](const PlyElement& e, unsigned i, const PlyProperty& p) {
    fail(path, fmt::format("{} {} of {}, property '{}': not a {} value, or the file ends "
                           "early",
                           e.name, i, e.count, p.name, p.list ? "list" : p.type));
  };
  static const std::vector<std::string> float_named{"x",  "y", "z", "nx", "ny",
                                                    "nz", "u", "v", "s",  "t"};
  static const std::vector<std::string> colour_named{
      "red", "green", "blue", "alpha", "diffuse_red", "diffuse_green", "diffuse_blue"};
  const auto named = [](const std::vector<std::string>& names, const std::string& n) {
    return std::find(names.begin(), names.end(), n) != names.end();
  };
  std::string token;
  for (const PlyElement& e : elements) {
    const bool vertex = e.name == "vertex", face = e.name == "face";
    for (unsigned i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        if (face && p.list && (p.name == "vertex_index" || p.name == "vertex_indices")) {
          unsigned n = 0, index = 0;
          in >> n;
          // Each index takes two characters at least: a larger count is a corrupt number.
          if (in && n > size / 2)
            fail(path, fmt::format("face {} of {} lists {} vertices, more than the file holds", i,
                                   e.count, n));
          for (unsigned k = 0; in && k < n; ++k) in >> index;
        } else if (!p.list && (vertex && named(float_named, p.name))) {
          float value = 0.0f;
          in >> value;
        } else if (!p.list && (vertex || face) && named(colour_named, p.name)) {
          float value = 0.0f;
          int level = 0;
          if (ply_float_type(p.type))
            in >> value;
          else
            in >> level;
        } else {
          in >> token;  // everything else is skipped one word at a time
        }
        if (!in) failed(e, i, p);
      }
    }
    if (face) break;  // OpenMesh stops after the faces
  }
}

void check_ply_tokens(const fs::path& path, std::uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  bool ascii = true;
  const auto elements = check_ply_header_tokens(in, path, ascii);
  if (elements && ascii) check_ply_ascii_body(in, path, *elements, size);
}

}  // namespace

DeclaredMesh check_ply(std::istream& in, const fs::path& path, std::uint64_t size) {
  Lines lines(in, '\0');
  std::string line;
  // OpenMesh trims the first line before comparing it ("ply\t" is a PLY to it; found by
  // fuzz_mesh_io, whose input then skipped every check below and hung OpenMesh).
  if (!lines.next(line)) return {};
  const auto first = line.find_first_not_of(" \t\r\v\f");
  const auto last = line.find_last_not_of(" \t\r\v\f");
  if (first == std::string::npos || line.substr(first, last - first + 1) != "ply") return {};
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t min_bytes = 0;  // the smallest one element can be in this format
  };
  std::vector<Element> elements;
  bool ascii = true, ended = false;
  constexpr std::uint64_t kMaxHeaderLines = 10000;
  while (!ended && lines.next(line)) {
    if (lines.number() > kMaxHeaderLines)
      fail(path, fmt::format("no end_header in the first {} lines", kMaxHeaderLines));
    const std::vector<std::string> t = split(line);
    if (t.empty()) continue;
    if (t[0] == "end_header") {
      ended = true;
    } else if (t[0] == "format" && t.size() > 1) {
      ascii = t[1] == "ascii";
    } else if (t[0] == "element") {
      const auto count = t.size() == 3 ? parse_count(t[2]) : std::nullopt;
      if (!count)
        fail(path, fmt::format("line {}: '{}' is not 'element <name> <non-negative count>'",
                               lines.number(), line));
      elements.push_back({t[1], *count, 0});
    } else if (t[0] == "property" && !elements.empty()) {
      Element& e = elements.back();
      // A face's index list needs three entries to be a face; other lists may be empty.
      const bool face_list = t.size() == 5 && t[1] == "list" && e.name == "face";
      if (t.size() == 5 && t[1] == "list")
        e.min_bytes += ascii ? 2 + (face_list ? 6 : 0)
                             : ply_type_size(t[2]) + (face_list ? 3 * ply_type_size(t[3]) : 0);
      else if (t.size() >= 3)
        e.min_bytes += ascii ? 2 : ply_type_size(t[1]);
    }
  }
  if (!ended) fail(path, "the header has no end_header line: truncated or not a PLY file");
  std::uint64_t needed = 0;
  std::string what;
  DeclaredMesh declared;
  for (const Element& e : elements) {
    needed = plus(needed, times(e.count, std::max<std::uint64_t>(e.min_bytes, 1)));
    what += fmt::format("{}{} {}", what.empty() ? "" : ", ", e.count, e.name);
    if (e.name == "vertex") declared.vertices = e.count;
    if (e.name == "face") declared.faces = e.count;
  }
  require_room(path, what.empty() ? "no element" : what + " elements", needed,
               size - std::min(size, offset_of(in, size)));
  if (ascii) reject_non_finite_tokens(path, lines);
  check_ply_tokens(path, size);  // last: the checks above give the clearer messages
  return declared;
}

}  // namespace ccm::detail
