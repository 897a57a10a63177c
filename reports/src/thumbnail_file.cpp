#include "thumbnail_file.hpp"

#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/reports/shard_manifest.hpp>
#include <ccm/util/atomic_file.hpp>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

namespace ccm::reports::detail {
namespace {

// Host byte order: a shard and its merge run the same build on the same kind of machine.
constexpr char kMagic[8] = {'C', 'C', 'M', 'T', 'H', 'M', 'B', '1'};
constexpr char kSubjectMagic[8] = {'C', 'C', 'M', 'S', 'U', 'B', 'J', '1'};

template <typename T>
void put(std::string& blob, const T& value) {
  blob.append(reinterpret_cast<const char*>(&value), sizeof value);
}

void put_string(std::string& blob, const std::string& text) {
  put(blob, static_cast<std::uint64_t>(text.size()));
  blob.append(text);
}

// Reads a subject file front to back; any overrun is a damaged file.
class Reader {
 public:
  Reader(std::string blob, const std::filesystem::path& path)
      : blob_(std::move(blob)), path_(path) {}
  template <typename T>
  T get() {
    T value;
    take(&value, sizeof value);
    return value;
  }
  std::string get_string() {
    std::string text(count(1), '\0');
    take(text.data(), text.size());
    return text;
  }
  // An element count, checked against what is left so a damaged count cannot allocate much.
  std::size_t count(std::size_t element_size) {
    const auto n = get<std::uint64_t>();
    if (n > (blob_.size() - at_) / element_size) damaged();
    return static_cast<std::size_t>(n);
  }
  void take(void* out, std::size_t size) {
    if (blob_.size() - at_ < size) damaged();
    if (size == 0) return;  // an empty list's data() may be null, which memcpy may not take
    std::memcpy(out, blob_.data() + at_, size);
    at_ += size;
  }
  bool done() const { return at_ == blob_.size(); }
  [[noreturn]] void damaged() const {
    throw InputError(fmt::format("{}: truncated or damaged shard subject file", path_.string()));
  }

 private:
  std::string blob_;
  std::filesystem::path path_;
  std::size_t at_ = 0;
};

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

void write_sheet_subject(const SheetSubject& subject, const std::vector<bool>& keep,
                         const std::filesystem::path& path) {
  std::string blob(kSubjectMagic, sizeof kSubjectMagic);
  put_string(blob, subject.label);
  put(blob, static_cast<std::uint8_t>(subject.is_reference));
  const std::size_t frames = subject.positions->size();
  put(blob, static_cast<std::uint64_t>(frames));
  for (std::size_t f = 0; f < frames; ++f) {
    put(blob, static_cast<std::uint8_t>(subject.skipped[f]));
    put_string(blob, subject.captions[f]);
    const std::vector<std::uint32_t>& faces = subject.highlighted[f];
    put(blob, static_cast<std::uint64_t>(faces.size()));
    blob.append(reinterpret_cast<const char*>(faces.data()), faces.size() * sizeof(std::uint32_t));
    const std::vector<Vec3>& p = (*subject.positions)[f];
    const std::size_t n = keep[f] ? p.size() : 0;
    put(blob, static_cast<std::uint64_t>(n));
    for (std::size_t v = 0; v < n; ++v)
      for (int k = 0; k < 3; ++k) put(blob, p[v][k]);
  }
  write_text_atomically(path, blob, Overwrite::kYes);
}

SheetSubject read_sheet_subject(const std::filesystem::path& path,
                                std::vector<std::vector<Vec3>>& positions) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot read the shard's subject file", path.string()));
  Reader reader(std::string{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()},
                path);
  char magic[sizeof kSubjectMagic];
  reader.take(magic, sizeof magic);
  if (std::memcmp(magic, kSubjectMagic, sizeof magic) != 0)
    throw InputError(fmt::format("{}: not a ccm-suite shard subject file", path.string()));
  SheetSubject subject;
  subject.label = reader.get_string();
  subject.is_reference = reader.get<std::uint8_t>() != 0;
  const std::size_t frames = reader.count(1);
  positions.assign(frames, {});
  for (std::size_t f = 0; f < frames; ++f) {
    subject.skipped.push_back(reader.get<std::uint8_t>() != 0);
    subject.captions.push_back(reader.get_string());
    std::vector<std::uint32_t>& faces =
        subject.highlighted.emplace_back(reader.count(sizeof(std::uint32_t)));
    reader.take(faces.data(), faces.size() * sizeof(std::uint32_t));
    positions[f].resize(reader.count(3 * sizeof(double)));
    for (Vec3& p : positions[f])
      for (int k = 0; k < 3; ++k) p[k] = reader.get<double>();
  }
  if (!reader.done()) reader.damaged();
  subject.positions = &positions;
  return subject;
}

std::string sheet_subject_path(const std::string& scene, const std::string& animation,
                               const std::string& row) {
  return fmt::format("{}/{}/{}/{}.subject", kShardThumbnailFolder, scene, animation, row);
}

std::string thumbnail_path(const std::string& scene, const std::string& animation,
                           const std::string& method, const std::string& view, int frame) {
  return fmt::format("{}/{}/{}/{}/{}_{:03d}.thumb", kShardThumbnailFolder, scene, animation, method,
                     view, frame);
}

}  // namespace ccm::reports::detail
