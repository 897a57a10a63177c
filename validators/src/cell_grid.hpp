#pragma once
// Private to validators: the cells of a dense uniform grid over a box, shared by FaceGrid
// (nearest-face queries) and overlapping_box_pairs (self-intersection candidates).
#include <algorithm>
#include <array>
#include <ccm/core/geometry_types.hpp>
#include <cmath>
#include <cstddef>

namespace ccm::validators::detail {

class CellGrid {
 public:
  CellGrid() = default;
  // Cells of about `preferred` size over [low, high] (the box's own size when `preferred` is
  // not a positive number), enlarged until there are at most `max_cells`: dense cells, so
  // memory and clearing stay linear in what the caller stores.
  CellGrid(const Vec3& low, const Vec3& high, double preferred, double max_cells) : origin_(low) {
    const Vec3 extent = high - low;
    double size = preferred;
    if (!(size > 0.0) || !std::isfinite(size)) size = std::max(extent.maxCoeff(), 1.0);
    const auto count = [&](double s) {
      return (std::floor(extent.x() / s) + 1) * (std::floor(extent.y() / s) + 1) *
             (std::floor(extent.z() / s) + 1);
    };
    while (count(size) > max_cells) size *= 1.25;
    size_ = size;
    for (int k = 0; k < 3; ++k) cells_[k] = static_cast<int>(std::floor(extent[k] / size)) + 1;
  }

  // The cell holding p, clamped to the grid (monotone in each coordinate).
  std::array<int, 3> cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
      const double u = std::floor((p[k] - origin_[k]) / size_);
      c[k] = u <= 0.0 ? 0 : (u >= cells_[k] - 1 ? cells_[k] - 1 : static_cast<int>(u));
    }
    return c;
  }
  bool contains(int x, int y, int z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < cells_[0] && y < cells_[1] && z < cells_[2];
  }
  std::size_t index(const std::array<int, 3>& c) const {
    return (static_cast<std::size_t>(c[2]) * cells_[1] + c[1]) * cells_[0] + c[0];
  }
  Vec3 low_corner(const std::array<int, 3>& c) const {
    return origin_ + size_ * Vec3(c[0], c[1], c[2]);
  }
  const std::array<int, 3>& cells() const { return cells_; }
  std::size_t cell_count() const {
    return static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  }
  double cell_size() const { return size_; }

 private:
  Vec3 origin_ = Vec3::Zero();
  double size_ = 1.0;
  std::array<int, 3> cells_{1, 1, 1};
};

// visit(cell) for every cell from a to b inclusive, x fastest.
template <class Visit>
void for_cells(const std::array<int, 3>& a, const std::array<int, 3>& b, Visit visit) {
  for (int z = a[2]; z <= b[2]; ++z)
    for (int y = a[1]; y <= b[1]; ++y)
      for (int x = a[0]; x <= b[0]; ++x) visit(std::array<int, 3>{x, y, z});
}

}  // namespace ccm::validators::detail
