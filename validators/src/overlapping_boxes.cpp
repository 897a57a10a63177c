#include "overlapping_boxes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cell_grid.hpp"

namespace ccm::validators::detail {
namespace {

// A box covering more cells than this is tested from the cells instead of stored in them.
constexpr std::size_t kLargeBoxCells = 64;

bool intersect(const AxisBox& a, const AxisBox& b) {
  return a.low.x() <= b.high.x() && b.low.x() <= a.high.x() && a.low.y() <= b.high.y() &&
         b.low.y() <= a.high.y() && a.low.z() <= b.high.z() && b.low.z() <= a.high.z();
}

CellGrid fit_grid(std::span<const AxisBox> boxes) {
  Vec3 low = Vec3::Constant(std::numeric_limits<double>::infinity()), high = -low;
  double extent_sum = 0.0;
  for (const AxisBox& b : boxes) {
    low = low.cwiseMin(b.low);
    high = high.cwiseMax(b.high);
    extent_sum += (b.high - b.low).maxCoeff();
  }
  // Cells the size of a typical box: each box meets a few cells, each cell a few boxes.
  return CellGrid(low, high, extent_sum / static_cast<double>(boxes.size()),
                  8.0 * static_cast<double>(boxes.size()) + 1024.0);
}

}  // namespace

// Each intersecting pair meets in the cell of its intersection's low corner (a point of both
// boxes, so a cell both are listed in): a pair is reported from that cell only. That cell is
// the larger of the two boxes' low cells on each axis (cell_of is monotone).
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_box_pairs(
    std::span<const AxisBox> boxes) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (boxes.size() < 2) return pairs;
  const CellGrid grid = fit_grid(boxes);
  const std::array<int, 3> cells = grid.cells();
  std::vector<std::uint32_t> start(grid.cell_count() + 1, 0), large;
  std::vector<std::array<int, 6>> range(boxes.size());
  for (std::uint32_t i = 0; i < boxes.size(); ++i) {
    const std::array<int, 3> a = grid.cell_of(boxes[i].low), b = grid.cell_of(boxes[i].high);
    range[i] = {a[0], a[1], a[2], b[0], b[1], b[2]};
    const std::size_t spanned = static_cast<std::size_t>(b[0] - a[0] + 1) * (b[1] - a[1] + 1) *
                                static_cast<std::size_t>(b[2] - a[2] + 1);
    if (spanned > kLargeBoxCells) {
      large.push_back(i);
      continue;
    }
    for_cells(a, b, [&](const std::array<int, 3>& c) { ++start[grid.index(c) + 1]; });
  }
  for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> members(start.back());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    std::size_t next_large = 0;
    for (std::uint32_t i = 0; i < boxes.size(); ++i) {
      if (next_large < large.size() && large[next_large] == i) {
        ++next_large;
        continue;
      }
      const std::array<int, 6>& r = range[i];
      for_cells({r[0], r[1], r[2]}, {r[3], r[4], r[5]},
                [&](const std::array<int, 3>& c) { members[fill[grid.index(c)]++] = i; });
    }
  }
  const auto is_home = [&](std::uint32_t i, std::uint32_t j, const std::array<int, 3>& c) {
    return std::max(range[i][0], range[j][0]) == c[0] &&
           std::max(range[i][1], range[j][1]) == c[1] && std::max(range[i][2], range[j][2]) == c[2];
  };
  const auto report = [&](std::uint32_t i, std::uint32_t j) {
    pairs.emplace_back(std::min(i, j), std::max(i, j));
  };
  pairs.reserve(8 * boxes.size());
  for (int z = 0; z < cells[2]; ++z)
    for (int y = 0; y < cells[1]; ++y)
      for (int x = 0; x < cells[0]; ++x) {
        const std::array<int, 3> cell{x, y, z};
        const std::size_t c = grid.index(cell);
        for (std::uint32_t u = start[c]; u < start[c + 1]; ++u) {
          const std::uint32_t i = members[u];
          const AxisBox& bi = boxes[i];
          for (std::uint32_t w = u + 1; w < start[c + 1]; ++w) {
            const std::uint32_t j = members[w];
            if (intersect(bi, boxes[j]) && is_home(i, j, cell)) report(i, j);
          }
        }
      }
  // A large box against the small boxes of its cells, then the large ones among themselves.
  for (const std::uint32_t i : large) {
    const std::array<int, 6>& r = range[i];
    for_cells({r[0], r[1], r[2]}, {r[3], r[4], r[5]}, [&](const std::array<int, 3>& cell) {
      const std::size_t c = grid.index(cell);
      for (std::uint32_t u = start[c]; u < start[c + 1]; ++u) {
        const std::uint32_t j = members[u];
        if (intersect(boxes[i], boxes[j]) && is_home(i, j, cell)) report(i, j);
      }
    });
  }
  for (std::size_t a = 0; a < large.size(); ++a)
    for (std::size_t b = a + 1; b < large.size(); ++b)
      if (intersect(boxes[large[a]], boxes[large[b]])) report(large[a], large[b]);
  return pairs;
}

}  // namespace ccm::validators::detail
