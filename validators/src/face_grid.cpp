#include "face_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "point_triangle_distance.hpp"

namespace ccm::validators::detail {
namespace {

// A face whose box covers more cells than this is a large face (see face_grid.hpp).
constexpr std::size_t kLargeFaceCells = 64;

}  // namespace

FaceGrid::FaceGrid(std::span<const Triangle> faces, std::span<const Vec3> points)
    : faces_(faces), points_(points) {
  if (faces.empty()) {
    cell_start_.assign(2, 0);
    return;
  }
  Vec3 low = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 high = -low;
  double edge_sum = 0.0;
  for (const Triangle& t : faces) {
    for (int i = 0; i < 3; ++i) {
      low = low.cwiseMin(points[t[i]]);
      high = high.cwiseMax(points[t[i]]);
      edge_sum += (points[t[i]] - points[t[(i + 1) % 3]]).norm();
    }
  }
  // Cells of about two edge lengths hold a handful of faces each on an even mesh.
  const double mean_edge = edge_sum / (3.0 * static_cast<double>(faces.size()));
  grid_ = CellGrid(low, high, 2.0 * mean_edge, 2.0 * static_cast<double>(faces.size()) + 1024.0);

  const std::size_t cell_count = grid_.cell_count();
  cell_start_.assign(cell_count + 1, 0);
  std::vector<std::array<int, 6>> ranges(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const Triangle& t = faces[f];
    const Vec3 lo = points[t[0]].cwiseMin(points[t[1]]).cwiseMin(points[t[2]]);
    const Vec3 hi = points[t[0]].cwiseMax(points[t[1]]).cwiseMax(points[t[2]]);
    const std::array<int, 3> a = grid_.cell_of(lo), b = grid_.cell_of(hi);
    ranges[f] = {a[0], a[1], a[2], b[0], b[1], b[2]};
    const std::size_t spanned = static_cast<std::size_t>(b[0] - a[0] + 1) * (b[1] - a[1] + 1) *
                                static_cast<std::size_t>(b[2] - a[2] + 1);
    if (spanned > kLargeFaceCells) {
      large_faces_.push_back(static_cast<std::uint32_t>(f));
      large_boxes_.push_back({lo, hi});
      ranges[f][0] = -1;
      continue;
    }
    for_cells(a, b, [&](const std::array<int, 3>& c) { ++cell_start_[grid_.index(c) + 1]; });
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_faces_.resize(cell_start_[cell_count]);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::array<int, 6>& r = ranges[f];
    if (r[0] < 0) continue;
    for_cells({r[0], r[1], r[2]}, {r[3], r[4], r[5]}, [&](const std::array<int, 3>& c) {
      cell_faces_[fill[grid_.index(c)]++] = static_cast<std::uint32_t>(f);
    });
  }
}

double FaceGrid::squared_distance_to_box(const Vec3& p, const Box& box) const {
  const Vec3 below = (box.low - p).cwiseMax(0.0);
  const Vec3 above = (p - box.high).cwiseMax(0.0);
  return (below + above).squaredNorm();
}

double FaceGrid::distance_to_face(const Vec3& p, std::uint32_t face) const {
  const Triangle& t = faces_[face];
  return distance_to_triangle(p, points_[t[0]], points_[t[1]], points_[t[2]]);
}

void FaceGrid::consider(const Vec3& p, std::uint32_t face, NearestFace& best) const {
  const double d = distance_to_face(p, face);
  if (d < best.distance || (d == best.distance && face < best.face)) best = {d, face};
}

// Cells are visited in shells of growing Chebyshev distance k from p's cell; no point of a
// shell-k cell is nearer to p than (k - 1) cell sizes, so the walk stops there.
NearestFace FaceGrid::nearest(const Vec3& p, NearestFace bound) const {
  NearestFace best = bound;
  for (std::size_t i = 0; i < large_faces_.size(); ++i)
    if (squared_distance_to_box(p, large_boxes_[i]) <= best.distance * best.distance)
      consider(p, large_faces_[i], best);
  if (cell_faces_.empty()) return best;
  const std::array<int, 3> c = grid_.cell_of(p);
  const std::array<int, 3>& cells = grid_.cells();
  const double size = grid_.cell_size();
  int last_shell = 0;
  for (int k = 0; k < 3; ++k) last_shell = std::max({last_shell, c[k], cells[k] - 1 - c[k]});
  auto visit_cell = [&](int x, int y, int z) {
    if (!grid_.contains(x, y, z)) return;
    const Vec3 low = grid_.low_corner({x, y, z});
    if (squared_distance_to_box(p, {low, low + Vec3::Constant(size)}) >
        best.distance * best.distance)
      return;
    const std::size_t cell = grid_.index({x, y, z});
    for (std::uint32_t i = cell_start_[cell]; i < cell_start_[cell + 1]; ++i)
      consider(p, cell_faces_[i], best);
  };
  for (int k = 0; k <= last_shell; ++k) {
    if (static_cast<double>(k - 1) * size > best.distance) break;
    for (int dx = -k; dx <= k; ++dx)
      for (int dy = -k; dy <= k; ++dy) {
        if (std::abs(dx) == k || std::abs(dy) == k) {
          for (int dz = -k; dz <= k; ++dz) visit_cell(c[0] + dx, c[1] + dy, c[2] + dz);
        } else {
          visit_cell(c[0] + dx, c[1] + dy, c[2] - k);
          if (k > 0) visit_cell(c[0] + dx, c[1] + dy, c[2] + k);
        }
      }
  }
  return best;
}

}  // namespace ccm::validators::detail
