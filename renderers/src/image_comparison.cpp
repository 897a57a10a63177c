#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/image_comparison.hpp>
#include <ccm/renderers/image_io.hpp>
#include <ccm/util/atomic_file.hpp>

#include "oiio_image_buffer.hpp"

namespace ccm::render {
namespace {

void write_difference(const Image& result, const Image& baseline, double gain,
                      const std::filesystem::path& path) {
  Image a = result, b = baseline;
  OIIO::ImageBuf buffer_a = detail::wrap(a), buffer_b = detail::wrap(b);
  OIIO::ImageBuf difference = OIIO::ImageBufAlgo::absdiff(buffer_a, buffer_b, {}, 1);
  OIIO::ImageBuf scaled = OIIO::ImageBufAlgo::mul(difference, static_cast<float>(gain), {}, 1);
  if (scaled.has_error())
    throw InputError(fmt::format("{}: cannot compute the difference image: {}", path.string(),
                                 scaled.geterror()));
  // The difference is a magnitude, not a colour: write it without sRGB encoding.
  write_atomically(path, Overwrite::kYes, [&](const std::filesystem::path& temporary) {
    scaled.specmod().attribute("oiio:ColorSpace", "sRGB");
    scaled.set_write_format(OIIO::TypeDesc::UINT8);
    if (!scaled.write(temporary.string()))
      throw InputError(fmt::format("{}: cannot write the difference image: {}", path.string(),
                                   scaled.geterror()));
  });
}

}  // namespace

ImageComparison compare_images(const Image& result, const Image& baseline,
                               const ComparisonThresholds& thresholds,
                               const std::filesystem::path& diff_output) {
  if (result.empty() || baseline.empty())
    throw InputError(fmt::format("image comparison: an image is empty ({}x{} against {}x{})",
                                 result.width, result.height, baseline.width, baseline.height));
  ImageComparison out;
  if (result.width != baseline.width || result.height != baseline.height) {
    out.sizes_differ = true;
    out.summary = fmt::format("FAIL: sizes differ ({}x{} against baseline {}x{})", result.width,
                              result.height, baseline.width, baseline.height);
    return out;
  }
  Image a = result, b = baseline;  // OIIO wraps mutable buffers
  const OIIO::ImageBuf buffer_a = detail::wrap(a), buffer_b = detail::wrap(b);
  const OIIO::ImageBufAlgo::CompareResults cr =
      OIIO::ImageBufAlgo::compare(buffer_a, buffer_b, static_cast<float>(thresholds.fail),
                                  static_cast<float>(thresholds.warn), 0.0f, 0.0f, OIIO::ROI(), 1);
  // cr.error only flags that some value failed; the inputs were checked above.
  out.pixel_count = result.pixel_count();
  out.failing_pixels = static_cast<std::size_t>(cr.nfail);
  out.warning_pixels = static_cast<std::size_t>(cr.nwarn);
  out.max_error = cr.maxerror;
  out.mean_error = cr.meanerror;
  out.rms_error = cr.rms_error;
  if (cr.maxerror > 0) {
    out.worst_x = cr.maxx;
    out.worst_y = cr.maxy;
    out.worst_channel = cr.maxc;
  }
  const double allowed = thresholds.fail_percent / 100.0 * static_cast<double>(out.pixel_count);
  const bool failed =
      static_cast<double>(out.failing_pixels) > allowed || out.max_error > thresholds.hard_fail;
  out.passed = !failed;
  out.warned = !failed && (out.failing_pixels > 0 || out.warning_pixels > 0);
  const char* verdict = failed ? "FAIL" : out.warned ? "WARN" : "PASS";
  out.summary = fmt::format(
      "{}: {} of {} pixels fail (> {:g}), {} warn (> {:g}); max error {:.6g} at ({}, {}) "
      "channel {}; mean {:.3g}, rms {:.3g}",
      verdict, out.failing_pixels, out.pixel_count, thresholds.fail, out.warning_pixels,
      thresholds.warn, out.max_error, out.worst_x, out.worst_y, out.worst_channel, out.mean_error,
      out.rms_error);
  if (!diff_output.empty() && out.max_error > 0) {
    const double gain = thresholds.diff_scale > 0 ? thresholds.diff_scale : 1.0 / out.max_error;
    write_difference(result, baseline, gain, diff_output);
  }
  return out;
}

ImageComparison compare_image_files(const std::filesystem::path& result,
                                    const std::filesystem::path& baseline,
                                    const ComparisonThresholds& thresholds,
                                    const std::filesystem::path& diff_output) {
  return compare_images(read_image(result), read_image(baseline), thresholds, diff_output);
}

}  // namespace ccm::render
