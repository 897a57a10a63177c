#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/image_io.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace ccm::render {
namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path folder = fs::path(CCM_BINARY_DIR) / "test-output" / "renderers";
  fs::create_directories(folder);
  return folder / name;
}

Image gradient() {
  Image image(7, 5);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) image.set(x, y, {x / 6.0f, y / 4.0f, 0.25f});
  return image;
}

TEST(ImageIo, PngStoresEightBitSrgb) {
  const fs::path path = scratch("gradient.png");
  write_png(gradient(), path, Overwrite::kYes);
  const Image read = read_image(path);
  ASSERT_EQ(read.width, 7);
  ASSERT_EQ(read.height, 5);
  const Image expected = encode_srgb(gradient());
  for (std::size_t i = 0; i < read.pixels.size(); ++i)
    EXPECT_NEAR(read.pixels[i], expected.pixels[i], 0.5 / 255.0 + 1e-6);
  // Linear 0.25 is sRGB ~0.537: the file is encoded, not linear.
  EXPECT_NEAR(read.at(0, 0)[2], 0.537, 0.005);
}

TEST(ImageIo, ExrStoresLinearHalfFloats) {
  const fs::path path = scratch("gradient.exr");
  write_exr(gradient(), path, Overwrite::kYes);
  const Image read = read_image(path);
  const Image expected = gradient();
  for (std::size_t i = 0; i < read.pixels.size(); ++i)
    EXPECT_NEAR(read.pixels[i], expected.pixels[i], 1e-3);  // half precision
}

TEST(ImageIo, ZeroSizeImageIsAClearError) {
  EXPECT_THROW(Image(0, 4), ccm::LogicError);
  try {
    write_png(Image{}, scratch("empty.png"), Overwrite::kYes);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("empty image"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(scratch("empty.png")));
}

TEST(ImageIo, UnwritableFolderIsAClearError) {
  // A folder below a regular file can never be created, even by root.
  const fs::path blocker = scratch("not-a-folder");
  { std::ofstream(blocker) << "x"; }
  const fs::path target = blocker / "frames" / "frame.png";
  try {
    write_png(gradient(), target, Overwrite::kYes);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_exr(gradient(), target, Overwrite::kYes), InputError);
}

TEST(ImageIo, FailedWritesLeaveNoFileBehind) {
  const fs::path folder = scratch("atomic");
  fs::remove_all(folder);
  fs::create_directories(folder);
  EXPECT_THROW(write_png(gradient(), folder / "frame.unknown-format", Overwrite::kYes), InputError);
  EXPECT_TRUE(fs::is_empty(folder));
  write_png(gradient(), folder / "frame.png", Overwrite::kYes);
  EXPECT_THROW(write_png(gradient(), folder / "frame.png", Overwrite::kNo), InputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator{}), 1);
}

TEST(ImageIo, MissingOrUnreadableFileIsAClearError) {
  EXPECT_THROW(read_image(scratch("does-not-exist.png")), InputError);
  const fs::path junk = scratch("junk.png");
  { std::ofstream(junk) << "not a png"; }
  try {
    read_image(junk);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ccm::render
