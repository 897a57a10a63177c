#include <algorithm>
#include <ccm/reports/sheet_columns.hpp>

namespace ccm::reports {

std::vector<std::size_t> sheet_columns(std::size_t frame_count, std::size_t max_columns) {
  std::vector<std::size_t> columns;
  if (frame_count == 0) return columns;
  max_columns = std::max<std::size_t>(max_columns, 2);
  if (frame_count <= max_columns) {
    for (std::size_t f = 0; f < frame_count; ++f) columns.push_back(f);
    return columns;
  }
  const std::size_t last = frame_count - 1;
  // The smallest exact stride that fits: (last / stride + 1) columns.
  const std::size_t enough = (3 * max_columns + 3) / 4;
  for (std::size_t stride = 1; stride <= last; ++stride) {
    if (last % stride != 0) continue;
    const std::size_t count = last / stride + 1;
    if (count > max_columns) continue;
    if (count < enough) break;  // larger strides only give fewer columns
    for (std::size_t f = 0; f <= last; f += stride) columns.push_back(f);
    return columns;
  }
  // Nearest to even spacing; with frame_count > max_columns the rounded indices are distinct.
  for (std::size_t c = 0; c < max_columns; ++c)
    columns.push_back((2 * c * last + (max_columns - 1)) / (2 * (max_columns - 1)));
  return columns;
}

}  // namespace ccm::reports
