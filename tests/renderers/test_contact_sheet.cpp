#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/contact_sheet.hpp>

namespace ccm::render {
namespace {

ContactSheet two_by_three() {
  ContactSheet sheet;
  sheet.title = "cylinder bend";
  sheet.row_labels = {"LBS", "CCM"};
  sheet.column_labels = {"0 deg", "60 deg", "120 deg"};
  for (int r = 0; r < 2; ++r) {
    std::vector<SheetCell> row;
    for (int c = 0; c < 3; ++c)
      row.push_back(
          {Image(24, 16, {0.1f * c, 0.5f, r * 1.0f}), "vol 0.97\nSI " + std::to_string(r * c)});
    sheet.rows.push_back(row);
  }
  return sheet;
}

int count_pixels(const Image& image, const Rgb& colour) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += image.at(x, y) == colour ? 1 : 0;
  return n;
}

TEST(ContactSheet, PastesEveryCellWholeAndLabelsTheGrid) {
  const ContactSheet sheet = two_by_three();
  const Image out = make_contact_sheet(sheet);
  ASSERT_FALSE(out.empty());
  EXPECT_GT(out.width, 3 * 24);
  EXPECT_GT(out.height, 2 * 16);
  // Each cell's colour is unique, and every one of its pixels is there.
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(count_pixels(out, sheet.rows[r][c].image.at(0, 0)), 24 * 16) << r << c;
  // Labels drew ink: dark pixels exist outside the cells.
  int dark = 0;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) dark += out.at(x, y)[0] < 0.3f && out.at(x, y)[1] < 0.3f;
  EXPECT_GT(dark, 50);
}

TEST(ContactSheet, MissingFontIsAClearError) {
  SheetStyle style;
  style.font = "/nonexistent/fonts/DroidSans.ttf";
  try {
    make_contact_sheet(two_by_three(), style);
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("/nonexistent/fonts/DroidSans.ttf"), std::string::npos) << message;
    EXPECT_NE(message.find("fonts-dejavu-core"), std::string::npos) << message;
  }
}

TEST(ContactSheet, MalformedGridsAreRejected) {
  ContactSheet ragged = two_by_three();
  ragged.rows[1].pop_back();
  EXPECT_THROW(make_contact_sheet(ragged), LogicError);
  ContactSheet labels = two_by_three();
  labels.row_labels.push_back("PSD");
  EXPECT_THROW(make_contact_sheet(labels), LogicError);
  ContactSheet columns = two_by_three();
  columns.column_labels.push_back("extra");
  EXPECT_THROW(make_contact_sheet(columns), LogicError);
  ContactSheet blank;
  blank.rows = {{SheetCell{}}};
  EXPECT_THROW(make_contact_sheet(blank), InputError);
  EXPECT_THROW(make_contact_sheet(ContactSheet{}), LogicError);
}

}  // namespace
}  // namespace ccm::render
