#include "viewer_data.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <ccm/reports/base64.hpp>
#include <ccm/util/atomic_file.hpp>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

namespace ccm::reports::detail {
namespace {

template <class T>
std::string encode(const std::vector<T>& values) {
  // Little-endian, as typed arrays on every platform a browser runs on read them.
  std::vector<std::uint8_t> bytes(values.size() * sizeof(T));
  for (std::size_t i = 0; i < values.size(); ++i)
    for (std::size_t b = 0; b < sizeof(T); ++b)
      bytes[i * sizeof(T) + b] =
          static_cast<std::uint8_t>((static_cast<std::uint64_t>(values[i]) >> (8 * b)) & 0xff);
  return base64(bytes);
}

bool finite(const std::vector<Vec3>& positions) {
  for (const Vec3& p : positions)
    if (!p.allFinite()) return false;
  return true;
}

}  // namespace

void write_viewer_data(const std::filesystem::path& path, const std::string& key, const Mesh& bind,
                       const std::vector<SheetSubject>& subjects,
                       const std::vector<std::size_t>& frames,
                       const std::vector<std::string>& labels) {
  using nlohmann::json;
  // Quantisation box: every shown position of every row, so all share one scale.
  Eigen::AlignedBox3d box;
  for (const SheetSubject& subject : subjects)
    for (std::size_t f : frames) {
      const std::vector<Vec3>& p = (*subject.positions)[f];
      if (subject.skipped[f] || p.empty() || !finite(p)) continue;
      for (const Vec3& q : p) box.extend(q);
    }
  if (box.isEmpty())
    for (const Vec3& q : bind.positions) box.extend(q);
  const Vec3 origin = box.min();
  Vec3 extent = box.max() - box.min();
  for (int k = 0; k < 3; ++k) extent[k] = std::max(extent[k], 1e-9);

  std::vector<std::uint32_t> triangles;
  triangles.reserve(bind.triangle_count() * 3);
  for (const Triangle& t : bind.triangles) triangles.insert(triangles.end(), t.begin(), t.end());

  json rows = json::array();
  for (const SheetSubject& subject : subjects) {
    json positions = json::array();
    json intersecting = json::array();
    for (std::size_t f : frames) {
      const std::vector<Vec3>& p = (*subject.positions)[f];
      if (subject.skipped[f] || p.empty() || !finite(p)) {
        positions.push_back(nullptr);  // the viewer shows "no picture" for this frame
        intersecting.push_back(json::array());
        continue;
      }
      std::vector<std::uint16_t> quantised(p.size() * 3);
      for (std::size_t v = 0; v < p.size(); ++v)
        for (int k = 0; k < 3; ++k)
          quantised[3 * v + k] = static_cast<std::uint16_t>(
              std::lround(std::clamp((p[v][k] - origin[k]) / extent[k], 0.0, 1.0) * 65535.0));
      positions.push_back(encode(quantised));
      intersecting.push_back(subject.highlighted[f]);
    }
    rows.push_back({{"label", subject.label},
                    {"positions", std::move(positions)},
                    {"intersecting", std::move(intersecting)}});
  }
  const json data{{"key", key},
                  {"frames", labels},
                  {"vertices", bind.vertex_count()},
                  {"triangles", encode(triangles)},
                  {"origin", {origin.x(), origin.y(), origin.z()}},
                  {"extent", {extent.x(), extent.y(), extent.z()}},
                  {"rows", std::move(rows)}};
  const std::string text = fmt::format(
      "// ccm-suite 3D viewer data (positions quantised to 16 bits over origin + extent)\n"
      "window.ccmViewerData = window.ccmViewerData || {{}};\n"
      "window.ccmViewerData[{}] = {};\n",
      json(key).dump(), data.dump());
  write_text_atomically(path, text, Overwrite::kYes);
}

}  // namespace ccm::reports::detail
