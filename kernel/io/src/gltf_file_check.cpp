#include "gltf_file_check.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

namespace ccm::detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::uint32_t le32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int b = 0; b < 4; ++b)
    v |= std::uint32_t{static_cast<unsigned char>(bytes[at + b])} << (8 * b);
  return v;
}

// The JSON text of a .gltf, or of a .glb's first chunk; nullopt when it is neither. A .glb
// whose lengths disagree with the file is refused: Assimp allocates what a chunk declares
// (3.3 GB for a 7 KB file, found by fuzz/fuzz_rig_import.cpp).
std::optional<std::string> gltf_json(const fs::path& path, const std::string& ext) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string bytes = buffer.str();
  if (ext == ".gltf") return bytes;
  // .glb: "glTF", version, length, then chunks of (length, type, data): JSON first.
  // (glTF 1.0's binary layout differs, and goes to another Assimp importer: not checked.)
  if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0 || le32(bytes, 4) != 2)
    return std::nullopt;
  const auto fail = [&](const std::string& problem) {
    throw InputError(fmt::format("{}: {}", path.string(), problem));
  };
  if (le32(bytes, 8) != bytes.size())
    fail(fmt::format("the GLB header declares {} bytes, the file has {}", le32(bytes, 8),
                     bytes.size()));
  for (std::size_t at = 12; at + 8 <= bytes.size();) {
    const std::uint64_t length = le32(bytes, at);
    if (length > bytes.size() - at - 8)
      fail(fmt::format("a GLB chunk at byte {} declares {} bytes, the file has {} after it", at,
                       length, bytes.size() - at - 8));
    at += 8 + length;
  }
  if (bytes.compare(16, 4, "JSON") != 0) return std::nullopt;  // the importer reports it
  return bytes.substr(20, le32(bytes, 12));
}

// A non-negative integer member, `fallback` when absent; nullopt when it is something else.
std::optional<std::uint64_t> count_member(const json& object, const char* key,
                                          std::uint64_t fallback) {
  const auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_number_unsigned()) return std::nullopt;
  return it->get<std::uint64_t>();
}

std::uint64_t component_count(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}

std::uint64_t component_size(std::uint64_t type) {
  switch (type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      return 0;
  }
}

}  // namespace

void check_gltf_file(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".gltf" && ext != ".glb") return;
  const std::optional<std::string> text = gltf_json(path, ext);
  if (!text) return;
  const json root = json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (!root.is_object()) return;
  const auto fail = [&](const std::string& problem) {
    throw InputError(fmt::format("{}: {}", path.string(), problem));
  };
  const auto array = [&](const char* key) -> const json& {
    static const json empty = json::array();
    const auto it = root.find(key);
    return it != root.end() && it->is_array() ? *it : empty;
  };
  const json& buffers = array("buffers");
  const json& views = array("bufferViews");
  const json& accessors = array("accessors");

  for (std::size_t v = 0; v < views.size(); ++v) {
    const json& view = views[v];
    if (!view.is_object()) fail(fmt::format("bufferViews[{}] is not an object", v));
    const auto buffer = count_member(view, "buffer", UINT64_MAX);
    const auto offset = count_member(view, "byteOffset", 0);
    const auto length = count_member(view, "byteLength", UINT64_MAX);
    if (!buffer || !offset || !length || *buffer == UINT64_MAX || *length == UINT64_MAX)
      fail(
          fmt::format("bufferViews[{}]: buffer, byteOffset or byteLength is missing or not a "
                      "non-negative integer",
                      v));
    if (*buffer >= buffers.size() || !buffers[*buffer].is_object()) continue;  // Assimp's
    const auto size = count_member(buffers[*buffer], "byteLength", 0);
    if (size && (*offset > *size || *length > *size - *offset))
      fail(fmt::format("bufferViews[{}] covers bytes {}..{} of a {}-byte buffer", v, *offset,
                       *offset + *length, *size));
  }
  for (std::size_t a = 0; a < accessors.size(); ++a) {
    const json& accessor = accessors[a];
    if (!accessor.is_object()) fail(fmt::format("accessors[{}] is not an object", a));
    if (!accessor.contains("bufferView")) continue;  // all zeros (or sparse): nothing read
    const auto view_index = count_member(accessor, "bufferView", 0);
    const auto offset = count_member(accessor, "byteOffset", 0);
    const auto count = count_member(accessor, "count", 0);
    const auto type = accessor.find("type");
    const auto component = count_member(accessor, "componentType", 0);
    if (!view_index || !offset || !count || !component || type == accessor.end() ||
        !type->is_string())
      fail(
          fmt::format("accessors[{}]: bufferView, byteOffset, count, componentType or type "
                      "is missing or of the wrong kind",
                      a));
    const std::uint64_t element = component_count(*type) * component_size(*component);
    if (element == 0 || *view_index >= views.size() || *count == 0) continue;  // Assimp's
    const json& view = views[*view_index];
    const std::uint64_t length = count_member(view, "byteLength", 0).value_or(0);
    const std::uint64_t stride = count_member(view, "byteStride", 0).value_or(0);
    const std::uint64_t step = stride > 0 ? stride : element;
    std::uint64_t end = 0;
    if (__builtin_mul_overflow(step, *count - 1, &end) ||
        __builtin_add_overflow(end, *offset, &end) || __builtin_add_overflow(end, element, &end) ||
        end > length)
      fail(
          fmt::format("accessors[{}]: {} elements of {} bytes from byte {} (stride {}) overrun "
                      "bufferViews[{}] of {} bytes",
                      a, *count, element, *offset, step, *view_index, length));
  }
}

}  // namespace ccm::detail
