#include "thumbnail_file.hpp"

#include <fmt/format.h>

#include <ccm/kernel/atomic_file.hpp>
#include <ccm/kernel/errors.hpp>
#include <ccm/reports/shard_manifest.hpp>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

namespace ccm::reports::detail {
namespace {

// Host byte order: a shard and its merge run the same build on the same kind of machine.
constexpr char kMagic[8] = {'C', 'C', 'M', 'T', 'H', 'M', 'B', '1'};

}  // namespace

void write_thumbnail(const render::Image& image, const std::filesystem::path& path) {
  std::string blob(kMagic, sizeof kMagic);
  const std::int32_t size[2] = {image.width, image.height};
  blob.append(reinterpret_cast<const char*>(size), sizeof size);
  blob.append(reinterpret_cast<const char*>(image.pixels.data()),
              image.pixels.size() * sizeof(float));
  write_text_atomically(path, blob, Overwrite::kYes);
}

render::Image read_thumbnail(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read the shard's thumbnail", path.string()));
  const std::string blob{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::int32_t size[2] = {0, 0};
  if (blob.size() < sizeof kMagic + sizeof size ||
      std::memcmp(blob.data(), kMagic, sizeof kMagic) != 0)
    throw InputError(fmt::format("{}: not a ccm-suite thumbnail", path.string()));
  std::memcpy(size, blob.data() + sizeof kMagic, sizeof size);
  const std::size_t header = sizeof kMagic + sizeof size;
  if (size[0] <= 0 || size[1] <= 0 ||
      blob.size() - header !=
          static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) * 3 * sizeof(float))
    throw InputError(fmt::format("{}: truncated thumbnail", path.string()));
  render::Image image(size[0], size[1]);
  std::memcpy(image.pixels.data(), blob.data() + header, image.pixels.size() * sizeof(float));
  return image;
}

std::string thumbnail_path(const std::string& scene, const std::string& animation,
                           const std::string& method, const std::string& view, int frame) {
  return fmt::format("{}/{}/{}/{}/{}_{:03d}.thumb", kShardThumbnailFolder, scene, animation, method,
                     view, frame);
}

}  // namespace ccm::reports::detail
