#include "mesh_file_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "mesh_file_scan.hpp"
#include "ply_file_check.hpp"

namespace ccm::detail {
namespace {

namespace fs = std::filesystem;
using namespace mesh_scan;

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
