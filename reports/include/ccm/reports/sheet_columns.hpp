#pragma once
// Which frames of an animation a contact sheet shows. A sheet of every frame of a long clip is
// thousands of pixels wide with thumbnails too small to read, so sheets show a few frames
// spread evenly over the animation, the first and the last always among them; the report's
// frames section still lists every frame.
#include <cstddef>
#include <vector>

namespace ccm::reports {

inline constexpr std::size_t kMaxSheetColumns = 8;

// Frame indices in increasing order, at most `max_columns` of them (at least 2 when the
// animation has 2 frames or more), the first and the last frame included. When an exact stride
// reaches the last frame with at least three quarters of `max_columns` columns (a 0-150 degree
// sweep in steps of 10 gives every 30 degrees), that stride is used, so a sweep's columns fall
// on round angles; otherwise the columns are the frames nearest to even spacing. Every frame
// when there are no more than `max_columns`. Empty for no frames.
std::vector<std::size_t> sheet_columns(std::size_t frame_count,
                                       std::size_t max_columns = kMaxSheetColumns);

}  // namespace ccm::reports
