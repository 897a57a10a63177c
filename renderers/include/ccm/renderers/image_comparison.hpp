#pragma once
// Image regression checks with OpenImageIO's compare and idiff-style thresholds.
//
// A pixel FAILS when any channel differs by more than `fail`, and WARNS when it does not
// fail but some channel differs by more than `warn`. The comparison:
//   - fails  when more than `fail_percent` % of the pixels fail, or any channel differs by
//            more than `hard_fail`, or the sizes differ;
//   - warns  (and passes) when it does not fail but at least one pixel fails or warns,
//            i.e. "something changed, but within the tolerance".
// This is clearer than idiff's rule, where a warning is only reachable through the warn
// threshold and failures tolerated by the fail percentage go unmentioned.
#include <ccm/renderers/image.hpp>
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>

namespace ccm::render {

struct ComparisonThresholds {
  double fail = 1.5 / 255.0;  // per channel; one 8-bit level of rounding passes silently
  double fail_percent = 0.0;
  double hard_fail = std::numeric_limits<double>::infinity();
  double warn = 0.5 / 255.0;
  double diff_scale = 0.0;  // diff image gain; 0 scales the largest difference to white
};

struct ImageComparison {
  bool passed = false;
  bool warned = false;
  bool sizes_differ = false;
  std::size_t failing_pixels = 0, warning_pixels = 0, pixel_count = 0;
  double max_error = 0.0, mean_error = 0.0, rms_error = 0.0;
  int worst_x = -1, worst_y = -1, worst_channel = -1;  // where max_error occurs
  std::string summary;                                 // one line for logs and reports
};

// Compares two images; when `diff_output` is not empty and the images differ at all, writes
// the scaled absolute difference there as a PNG (atomically). Throws InputError on an empty
// image or an unwritable diff path.
ImageComparison compare_images(const Image& result, const Image& baseline,
                               const ComparisonThresholds& thresholds = {},
                               const std::filesystem::path& diff_output = {});

// Same, reading both files (InputError naming a missing or unreadable file).
ImageComparison compare_image_files(const std::filesystem::path& result,
                                    const std::filesystem::path& baseline,
                                    const ComparisonThresholds& thresholds = {},
                                    const std::filesystem::path& diff_output = {});

}  // namespace ccm::render
