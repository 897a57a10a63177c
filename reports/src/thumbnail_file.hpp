#pragma once
// A contact sheet thumbnail stored exactly (its linear float pixels, not a PNG's 8 bits), so
// that `merge` builds the same sheets, byte for byte, as a single run that held every
// thumbnail in memory. Only shards write these; a merged report does not contain them.
// (internal)
#include <ccm/renderers/image.hpp>
#include <filesystem>
#include <string>

namespace ccm::reports::detail {

// Atomic. Throws InputError naming the file.
void write_thumbnail(const render::Image& image, const std::filesystem::path& path);
// Throws InputError naming the file when it is missing, truncated or not a thumbnail.
render::Image read_thumbnail(const std::filesystem::path& path);

// Relative to a shard folder.
std::string thumbnail_path(const std::string& scene, const std::string& animation,
                           const std::string& method, const std::string& view, int frame);

}  // namespace ccm::reports::detail
