#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/image_comparison.hpp>
#include <ccm/renderers/image_io.hpp>
#include <filesystem>

namespace ccm::render {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path folder = fs::path(CCM_BINARY_DIR) / "test-output" / "renderers-compare";
  fs::create_directories(folder);
  return folder / name;
}

Image pattern() {
  Image image(40, 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) image.set(x, y, {x / 40.0f, y / 30.0f, (x + y) % 2 * 0.5f});
  return image;
}

TEST(ImageComparison, AnImageComparedWithItselfPasses) {
  const ImageComparison result = compare_images(pattern(), pattern());
  EXPECT_TRUE(result.passed);
  EXPECT_FALSE(result.warned);
  EXPECT_EQ(result.failing_pixels, 0u);
  EXPECT_EQ(result.max_error, 0.0);
  EXPECT_EQ(result.pixel_count, 1200u);
}

TEST(ImageComparison, OneChangedPixelFailsAndIsReported) {
  Image changed = pattern();
  Rgb colour = changed.at(17, 9);
  colour[1] += 0.3f;
  changed.set(17, 9, colour);
  const fs::path diff = scratch("one-pixel-diff.png");
  fs::remove(diff);
  const ImageComparison result = compare_images(changed, pattern(), {}, diff);
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.failing_pixels, 1u);
  EXPECT_EQ(result.worst_x, 17);
  EXPECT_EQ(result.worst_y, 9);
  EXPECT_EQ(result.worst_channel, 1);
  EXPECT_NEAR(result.max_error, 0.3, 1e-6);
  EXPECT_NE(result.summary.find("FAIL"), std::string::npos);
  EXPECT_NE(result.summary.find("(17, 9)"), std::string::npos) << result.summary;

  // The diff image shows exactly that pixel, scaled to white.
  const Image d = read_image(diff);
  EXPECT_NEAR(d.at(17, 9)[1], 1.0, 1e-6);
  for (int y = 0; y < d.height; ++y)
    for (int x = 0; x < d.width; ++x)
      if (x != 17 || y != 9) {
        EXPECT_EQ(d.at(x, y), (Rgb{0, 0, 0}));
      }
}

TEST(ImageComparison, FailuresWithinTheFailPercentPassWithAWarning) {
  Image changed = pattern();
  changed.set(3, 3, {1, 1, 1});
  ComparisonThresholds tolerant;
  tolerant.fail_percent = 0.1;  // 1.2 pixels of 1200
  const ImageComparison result = compare_images(changed, pattern(), tolerant);
  EXPECT_TRUE(result.passed);
  EXPECT_TRUE(result.warned);
  // ... unless the hard limit is crossed.
  tolerant.hard_fail = 0.5;
  EXPECT_FALSE(compare_images(changed, pattern(), tolerant).passed);
}

TEST(ImageComparison, SmallDifferencesWarnWithoutFailing) {
  Image changed = pattern();
  Rgb colour = changed.at(0, 0);
  colour[0] += 1.0f / 255.0f;  // one 8-bit level: above warn, below fail
  changed.set(0, 0, colour);
  const ImageComparison result = compare_images(changed, pattern());
  EXPECT_TRUE(result.passed);
  EXPECT_TRUE(result.warned);
  EXPECT_EQ(result.failing_pixels, 0u);
  EXPECT_EQ(result.warning_pixels, 1u);
}

TEST(ImageComparison, FilesAreComparedAsStoredAndSizesMustMatch) {
  const fs::path a = scratch("a.png"), b = scratch("b.png");
  write_png(pattern(), a, Overwrite::kYes);
  write_png(pattern(), b, Overwrite::kYes);
  EXPECT_TRUE(compare_image_files(a, b).passed);
  write_png(Image(8, 8), b, Overwrite::kYes);
  const ImageComparison result = compare_image_files(a, b);
  EXPECT_FALSE(result.passed);
  EXPECT_TRUE(result.sizes_differ);
  EXPECT_THROW(compare_image_files(a, scratch("missing.png")), InputError);
  EXPECT_THROW(compare_images(Image{}, pattern()), InputError);
}

}  // namespace
}  // namespace ccm::render
