#pragma once
// Images to and from disk through OpenImageIO. Writes are atomic (a temporary beside the
// target, then a rename), so a crash never leaves a half picture that looks whole.
#include <ccm/renderers/image.hpp>
#include <ccm/util/atomic_file.hpp>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace ccm::render {

// 8-bit sRGB PNG for reports. Throws InputError naming the file when the image is empty,
// the folder cannot be written, or OpenImageIO fails.
void write_png(const Image& image, const std::filesystem::path& path, Overwrite overwrite);

// A picture as a PNG stores it: 8-bit sRGB, row-major RGB, top row first.
struct EncodedImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> bytes;  // width * height * 3
};

// The 8-bit sRGB values write_png stores for a linear image, each the byte OpenImageIO's own
// conversion gives encode_srgb's value (so a PNG of it is the same file), found in a table
// instead of a pow() per value. Quantising is a tenth of a write's cost: a caller can do it
// and hand the encoding and the file to another thread, which then holds a quarter the bytes.
EncodedImage quantise_srgb(const Image& linear);

// The PNG of quantised pixels; the same file as write_png of the image they came from, with
// the same errors.
void write_png(const EncodedImage& image, const std::filesystem::path& path,
               Overwrite overwrite);

// Half-float, linear EXR, for when exact values matter. Same errors.
void write_exr(const Image& image, const std::filesystem::path& path, Overwrite overwrite);

// Reads any format OpenImageIO knows into an Image. Values are as stored: an 8-bit sRGB PNG
// reads back as its encoded values in [0, 1], an EXR as linear values. Grey images are
// expanded to RGB. Throws InputError naming the file.
Image read_image(const std::filesystem::path& path);

// The sRGB-encoded copy of a linear image (what write_png stores, before quantisation).
Image encode_srgb(const Image& linear);

}  // namespace ccm::render
