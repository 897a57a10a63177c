#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/colour_map.hpp>
#include <cmath>

namespace ccm::render {
namespace {

double luminance(const Rgb& c) {
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

TEST(ColourMap, PerceptualMapsRiseInLuminance) {
  for (const char* name : {"viridis", "inferno"}) {
    const ColourMap map(name);
    double previous = -1;
    for (int i = 0; i <= 20; ++i) {
      const double l = luminance(map(i / 20.0));
      EXPECT_GT(l, previous) << name << " at " << i;
      previous = l;
    }
  }
}

TEST(ColourMap, ValuesClampAndNanIsNeutral) {
  const ColourMap map("turbo");
  EXPECT_EQ(map(-5.0), map(0.0));
  EXPECT_EQ(map(7.0), map(1.0));
  EXPECT_NE(map(0.0), map(1.0));
  const Rgb nan_colour = map(std::nan(""));
  EXPECT_EQ(nan_colour[0], nan_colour[1]);
  EXPECT_EQ(nan_colour[1], nan_colour[2]);
}

TEST(ColourMap, UnknownNameIsAClearError) {
  try {
    ColourMap map("rainbow-of-doom");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rainbow-of-doom"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ccm::render
