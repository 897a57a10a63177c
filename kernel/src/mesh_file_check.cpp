#include "mesh_file_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <ccm/kernel/errors.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::detail {
namespace {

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

// A token a reader would take for a number that is not finite: "nan", "inf", "-Infinity", or
// digits that overflow a double ("1e999"). Tokens that are no number at all are the reader's.
bool non_finite_number(const std::string& token) {
  const char* begin = token.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  return end != begin && !std::isfinite(value);
}

// Saturating, so that absurd counts compare as absurd instead of wrapping round.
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

// Lines of a text file, numbered from 1, with '\r' and everything after `comment` removed.
class Lines {
 public:
  Lines(std::istream& in, char comment) : in_(in), comment_(comment) {}
  bool next(std::string& line) {
    if (!std::getline(in_, line)) return false;
    ++number_;
    if (comment_) line = line.substr(0, line.find(comment_));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  // The next line with something on it.
  bool next_content(std::string& line) {
    while (next(line))
      // The whitespace split() uses: a line of "\v" or "\f" alone has no token (found by
      // fuzz_mesh_io: a token-less "content" line made check_off read tokens.front()).
      if (line.find_first_not_of(" \t\r\v\f\n") != std::string::npos) return true;
    return false;
  }
  std::uint64_t number() const { return number_; }

 private:
  std::istream& in_;
  char comment_;
  std::uint64_t number_ = 0;
};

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

// The vertex and face lines of an ASCII OFF: readers take a vertex that is not three finite
// numbers, or a face index outside the vertices, as something to skip or clamp.
void check_off_body(const fs::path& path, Lines& lines, std::uint64_t vertices,
                    std::uint64_t faces) {
  std::string line;
  for (std::uint64_t v = 0; v < vertices; ++v) {
    if (!lines.next_content(line))
      fail(path, fmt::format("the file ends after {} of its {} vertices: truncated", v, vertices));
    const std::vector<std::string> t = split(line);
    if (t.size() < 3)
      fail(path, fmt::format("line {}: vertex {} has {} coordinates, not 3", lines.number(), v,
                             t.size()));
    for (std::size_t k = 0; k < 3; ++k) {
      char* end = nullptr;
      const double x = std::strtod(t[k].c_str(), &end);
      if (end != t[k].c_str() + t[k].size())
        fail(path,
             fmt::format("line {}: vertex {}: '{}' is not a number", lines.number(), v, t[k]));
      if (!std::isfinite(x))
        fail(path, fmt::format("line {}: '{}' is not a finite number (vertex {})", lines.number(),
                               t[k], v));
    }
  }
  for (std::uint64_t f = 0; f < faces; ++f) {
    if (!lines.next_content(line))
      fail(path, fmt::format("the file ends after {} of its {} faces: truncated", f, faces));
    const std::vector<std::string> t = split(line);
    const auto k = parse_count(t.front());
    if (!k || *k < 3)
      fail(path, fmt::format("line {}: face {} starts with '{}'; a face needs a count of at "
                             "least 3 vertices",
                             lines.number(), f, t.front()));
    if (t.size() < *k + 1)
      fail(path, fmt::format("line {}: face {} lists {} vertices but holds only {} indices",
                             lines.number(), f, *k, t.size() - 1));
    for (std::uint64_t i = 1; i <= *k; ++i) {
      long long index = 0;
      const auto [end, error] = std::from_chars(t[i].data(), t[i].data() + t[i].size(), index);
      if (error != std::errc() || end != t[i].data() + t[i].size())
        fail(path,
             fmt::format("line {}: face {}: '{}' is not a vertex index", lines.number(), f, t[i]));
      if (index < 0 || static_cast<std::uint64_t>(index) >= vertices)
        fail(path, fmt::format("line {}: face {} refers to vertex {} but the file has {} "
                               "vertices",
                               lines.number(), f, index, vertices));
    }
  }
  reject_non_finite_tokens(path, lines);
}

DeclaredMesh check_off(std::ifstream& in, const fs::path& path, std::uint64_t size) {
  Lines lines(in, '#');
  std::string line;
  if (!lines.next_content(line)) return {};
  std::vector<std::string> tokens = split(line);
  const std::string& keyword = tokens.front();
  // OpenMesh takes any first word that starts with [ST][C][N][4][n]OFF for an OFF keyword,
  // then reads the counts from wherever the stream is; "OFFproperty" made it reserve 4.6 GB
  // for an uninitialised count (found by fuzz/fuzz_mesh_io.cpp).
  const std::size_t off = keyword.find_first_not_of("STCN4n");
  if (off != std::string::npos && keyword.compare(off, 3, "OFF") == 0 && keyword.size() != off + 3)
    fail(path, fmt::format("line {}: '{}' is not an OFF keyword ([ST][C][N][4][n]OFF)",
                           lines.number(), keyword));
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0) return {};
  const bool binary = tokens.size() > 1 && tokens[1] == "BINARY";
  const bool with_dimension = keyword.find('n') != std::string::npos;  // "nOFF": dimension first
  DeclaredMesh declared;
  std::uint64_t vertices = 0, faces = 0;
  if (binary) {
    // Binary counts are three int32 after the keyword line; the big-endian the format asks
    // for and the little-endian some writers use both get the benefit of the doubt.
    const std::uint64_t start = offset_of(in, size);
    std::array<unsigned char, 12> raw{};
    if (!in.read(reinterpret_cast<char*>(raw.data()), raw.size()))
      fail(path, "the binary OFF header ends before its vertex, face and edge counts");
    auto word = [&](int k, bool big) {
      std::uint32_t v = 0;
      for (int b = 0; b < 4; ++b) v |= std::uint32_t{raw[4 * k + (big ? 3 - b : b)]} << (8 * b);
      return std::uint64_t{v};
    };
    const std::uint64_t available = size - std::min(size, start + raw.size());
    const std::uint64_t be = plus(times(word(0, true), 12), times(word(1, true), 16));
    const std::uint64_t le = plus(times(word(0, false), 12), times(word(1, false), 16));
    require_room(path,
                 fmt::format("{} vertices and {} faces", std::min(word(0, true), word(0, false)),
                             std::min(word(1, true), word(1, false))),
                 std::min(be, le), available);
    return declared;
  }
  tokens.erase(tokens.begin());
  if (tokens.empty()) {
    if (!lines.next_content(line))
      fail(path, "the header ends before its vertex, face and edge counts");
    tokens = split(line);
  }
  if (with_dimension && !tokens.empty()) tokens.erase(tokens.begin());
  if (tokens.size() < 2)
    fail(path, fmt::format("line {}: expected the vertex, face and edge counts, got '{}'",
                           lines.number(), line));
  const auto v = parse_count(tokens[0]);
  const auto f = parse_count(tokens[1]);
  if (!v || !f)
    fail(path, fmt::format("line {}: the counts '{} {}' are not non-negative integers",
                           lines.number(), tokens[0], tokens[1]));
  vertices = *v;
  faces = *f;
  // The shortest text an ASCII vertex ("0 0 0\n") and triangle ("3 0 1 2\n") can take.
  const std::uint64_t available = size - std::min(size, offset_of(in, size));
  require_room(path, fmt::format("{} vertices and {} faces", vertices, faces),
               plus(times(vertices, 6), times(faces, 8)), available);
  check_off_body(path, lines, vertices, faces);
  declared.vertices = vertices;
  declared.faces = faces;
  return declared;
}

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

DeclaredMesh check_ply(std::ifstream& in, const fs::path& path, std::uint64_t size) {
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

DeclaredMesh check_stl(std::ifstream& in, const fs::path& path, std::uint64_t size) {
  std::array<unsigned char, 84> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const std::uint64_t got = static_cast<std::uint64_t>(in.gcount());
  const bool solid = got >= 5 && std::string_view(reinterpret_cast<const char*>(head.data()), 5) ==
                                     std::string_view("solid");
  std::uint64_t triangles = 0;
  if (got == head.size())
    for (int b = 0; b < 4; ++b) triangles |= std::uint64_t{head[80 + b]} << (8 * b);
  const std::uint64_t binary_size = plus(84, times(triangles, 50));
  DeclaredMesh declared;
  // OpenMesh reads a file as binary STL exactly when its size is 84 + 50 x the count.
  if (got == head.size() && binary_size == size) {
    declared.faces = declared.triangles = triangles;
    return declared;
  }
  if (!solid) {
    if (got < head.size())
      fail(path, fmt::format("{} bytes: too short for a binary STL (84-byte header) and not an "
                             "ASCII one (no 'solid' line)",
                             size));
    require_room(path, fmt::format("{} triangles", triangles), binary_size - 84, size - 84);
    fail(path, fmt::format("a binary STL of {} triangles is {} bytes, the file has {}; and it is "
                           "not an ASCII STL (no 'solid' line)",
                           triangles, binary_size, size));
  }
  in.clear();
  in.seekg(0);
  Lines lines(in, '\0');
  std::string line;
  std::uint64_t facets = 0;
  while (lines.next(line)) {
    const std::vector<std::string> t = split(line);
    if (t.empty()) continue;
    if (t[0] == "facet") ++facets;
    if (t[0] == "vertex" || t[0] == "facet")
      for (const std::string& token : t)
        if (non_finite_number(token))
          fail(path, fmt::format("line {}: '{}' is not a finite number", lines.number(), token));
  }
  declared.faces = declared.triangles = facets;
  return declared;
}

DeclaredMesh check_obj(std::ifstream& in, const fs::path& path) {
  Lines lines(in, '#');
  std::string line;
  std::uint64_t vertices = 0, faces = 0, triangles = 0;
  while (lines.next(line)) {
    const std::vector<std::string> t = split(line);
    if (t.empty()) continue;
    if (t[0] == "v") {
      if (t.size() < 4)
        fail(path, fmt::format("line {}: vertex {} has {} coordinates, not 3", lines.number(),
                               vertices + 1, t.size() - 1));
      for (std::size_t k = 1; k < t.size(); ++k)
        if (non_finite_number(t[k]))
          fail(path, fmt::format("line {}: vertex {} has a non-finite coordinate '{}'",
                                 lines.number(), vertices + 1, t[k]));
      ++vertices;
    } else if (t[0] == "f") {
      if (t.size() < 4)
        fail(path, fmt::format("line {}: a face needs at least 3 vertices, this one has {}",
                               lines.number(), t.size() - 1));
      for (std::size_t k = 1; k < t.size(); ++k) {
        const std::string index = t[k].substr(0, t[k].find('/'));
        long long i = 0;
        const auto [end, error] = std::from_chars(index.data(), index.data() + index.size(), i);
        if (error != std::errc() || end != index.data() + index.size())
          fail(path,
               fmt::format("line {}: face vertex '{}' is not an index", lines.number(), t[k]));
        // OBJ indices count from 1; negative ones count back from the last vertex so far.
        const auto n = static_cast<long long>(vertices);
        if (i == 0 || i > n || i < -n)
          fail(path, fmt::format("line {}: face refers to vertex {} but only {} vertices are "
                                 "defined before it",
                                 lines.number(), i, n));
      }
      ++faces;
      triangles += t.size() - 3;
    }
  }
  DeclaredMesh declared;
  declared.vertices = vertices;
  declared.faces = faces;
  declared.triangles = triangles;
  return declared;
}

std::string lower_extension(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

DeclaredMesh check_mesh_file(const fs::path& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".off" && ext != ".ply" && ext != ".stl" && ext != ".obj") return {};
  std::error_code ec;
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) fail(path, fmt::format("cannot read its size: {}", ec.message()));
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open it");
  if (ext == ".off") return check_off(in, path, size);
  if (ext == ".ply") return check_ply(in, path, size);
  if (ext == ".stl") return check_stl(in, path, size);
  return check_obj(in, path);
}

}  // namespace ccm::detail
