#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <bit>
#include <ccm/core/errors.hpp>
#include <ccm/renderers/image_io.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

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

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// What the bytes of a PNG were before the table: OpenImageIO's own conversion of
// encode_srgb's floats, the whole buffer at once (its vector path).
std::vector<std::uint8_t> converted_by_openimageio(const Image& linear) {
  const Image encoded = encode_srgb(linear);
  std::vector<std::uint8_t> bytes(encoded.pixels.size());
  OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, encoded.pixels.data(), OIIO::TypeDesc::UINT8,
                             bytes.data(), static_cast<int>(bytes.size()));
  return bytes;
}

// Values in one row of pixels, three per pixel (padded with zeros).
Image row_of(const std::vector<float>& values) {
  Image image(static_cast<int>((values.size() + 2) / 3), 1);
  std::copy(values.begin(), values.end(), image.pixels.begin());
  return image;
}

// quantise_srgb looks the byte up in a table of the steps of the conversion: it must give
// OpenImageIO's byte for every value. Checked on a sweep of [0, 1] by bit pattern, on every
// value within 512 floats of each step the sweep finds (where a table that misplaced a step,
// or a conversion that is not monotonic, would differ) and on values outside [0, 1].
TEST(ImageIo, QuantisedBytesAreOpenImageIOsConversionOfTheSrgbValues) {
  const std::uint32_t one = std::bit_cast<std::uint32_t>(1.0f);
  std::vector<float> sweep;
  for (std::uint32_t bits = 0; bits <= one; bits += 997)
    sweep.push_back(std::bit_cast<float>(bits));
  sweep.push_back(1.0f);
  const std::vector<std::uint8_t> sweep_bytes = converted_by_openimageio(row_of(sweep));
  std::vector<float> values = sweep;
  int steps = 0;
  for (std::size_t i = 1; i < sweep.size(); ++i) {
    if (sweep_bytes[i] == sweep_bytes[i - 1]) continue;
    ++steps;
    const std::uint32_t at = std::bit_cast<std::uint32_t>(sweep[i]);
    for (std::uint32_t bits = at - 997; bits <= std::min(at + 512, one); ++bits)
      values.push_back(std::bit_cast<float>(bits));
  }
  EXPECT_EQ(steps, 255);  // every byte value is reached
  for (float special :
       {-0.0f, -1e-30f, -1.0f, 1.0000001f, 2.0f, 1e30f, std::numeric_limits<float>::infinity(),
        -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
        std::numeric_limits<float>::denorm_min()})
    values.push_back(special);
  const Image image = row_of(values);
  const EncodedImage quantised = quantise_srgb(image);
  const std::vector<std::uint8_t> expected = converted_by_openimageio(image);
  ASSERT_EQ(quantised.bytes.size(), expected.size());
  EXPECT_EQ(quantised.width, image.width);
  EXPECT_EQ(quantised.height, image.height);
  std::size_t differences = 0;
  for (std::size_t i = 0; i < expected.size(); ++i)
    if (quantised.bytes[i] != expected[i] && differences++ < 5)
      ADD_FAILURE() << "value " << image.pixels[i] << ": " << int(quantised.bytes[i]) << " vs "
                    << int(expected[i]);
  EXPECT_EQ(differences, 0u);
}

// The PNG of the quantised bytes is the file OpenImageIO writes from the sRGB floats.
TEST(ImageIo, PngIsTheFileOpenImageIOWritesFromTheSrgbFloats) {
  Image image(61, 37);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      image.set(x, y, {x / 60.0f, std::pow(y / 36.0f, 3.0f), 0.5f * std::sin(0.3f * x * y) + 0.5f});
  const fs::path ours = scratch("quantised.png");
  const fs::path theirs = scratch("from-floats.png");
  write_png(image, ours, Overwrite::kYes);
  Image encoded = encode_srgb(image);
  OIIO::ImageBuf buffer(OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT),
                        encoded.pixels.data());
  buffer.specmod().attribute("oiio:ColorSpace", "sRGB");
  buffer.set_write_format(OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(buffer.write(theirs.string())) << buffer.geterror();
  EXPECT_TRUE(file_bytes(ours) == file_bytes(theirs));
  EXPECT_GT(file_bytes(ours).size(), 100u);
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
