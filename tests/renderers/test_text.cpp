#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/colour_bar.hpp>
#include <ccm/renderers/text.hpp>

namespace ccm::render {
namespace {

int inked(const Image& image, const Rgb& background) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += image.at(x, y) != background ? 1 : 0;
  return n;
}

TEST(Text, DejaVuSansDrawsAndMeasures) {
  Image image(120, 30, {1, 1, 1});
  draw_text(image, 4, 20, "CCM 90 deg", 14, {0, 0, 0});
  EXPECT_GT(inked(image, {1, 1, 1}), 40);
  const TextExtent extent = measure_text("CCM 90 deg", 14);
  EXPECT_GT(extent.width, 40);
  EXPECT_LT(extent.width, 120);
  EXPECT_GT(extent.height, 5);
}

TEST(Text, MissingFontIsAClearError) {
  Image image(10, 10);
  EXPECT_THROW(draw_text(image, 0, 5, "x", 8, {1, 1, 1}, TextAlign::kLeft, "/no/such.ttf"),
               InputError);
  EXPECT_THROW(measure_text("x", 8, "/no/such.ttf"), InputError);
  EXPECT_THROW(draw_colour_bar(image, ColourMap("viridis"), 0, 1, "", "/no/such.ttf"), InputError);
}

TEST(Text, ColourBarShowsTheMapFromMaxAtTopToMinAtBottom) {
  const Rgb background = {1, 1, 1};
  Image image(200, 160, background);
  const ColourMap map("viridis");
  draw_colour_bar(image, map, 0.0, 2.5, "strain", default_font());
  // Find the bar: the rightmost column that holds the map's top colour.
  int bar_x = -1;
  for (int x = image.width - 1; x >= 0 && bar_x < 0; --x)
    for (int y = 0; y < image.height; ++y)
      if (image.at(x, y) == map(1.0)) bar_x = x;
  ASSERT_GE(bar_x, 0);
  int top = -1, bottom = -1;
  for (int y = 0; y < image.height; ++y) {
    if (image.at(bar_x, y) == map(1.0) && top < 0) top = y;
    if (image.at(bar_x, y) == map(0.0)) bottom = y;
  }
  EXPECT_GE(top, 0);
  EXPECT_GT(bottom, top);
  EXPECT_GT(inked(image, background), (bottom - top) * 4);  // bar plus the range's text
}

}  // namespace
}  // namespace ccm::render
