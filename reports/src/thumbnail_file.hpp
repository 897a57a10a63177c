#pragma once
// A contact sheet thumbnail stored exactly (its linear float pixels, not a PNG's 8 bits), so
// that `merge` builds the same sheets, byte for byte, as a single run that held every
// thumbnail in memory. Only shards write these; a merged report does not contain them.
// (internal)
#include <ccm/renderers/image.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "sheet_views.hpp"

namespace ccm::reports::detail {

// Atomic. Throws InputError naming the file.
void write_thumbnail(const render::Image& image, const std::filesystem::path& path);
// Throws InputError naming the file when it is missing, truncated or not a thumbnail.
render::Image read_thumbnail(const std::filesystem::path& path);

// Relative to a shard folder.
std::string thumbnail_path(const std::string& scene, const std::string& animation,
                           const std::string& method, const std::string& view, int frame);

// One row of an animation's close-ups, heat maps and viewer data (sheet_views.hpp), stored
// exactly (positions as doubles) by a shard for `merge`: its label, per frame whether it is
// skipped, its caption, its highlighted faces and, for the frames in `keep`, its positions
// (the other frames are stored without). Atomic; throws InputError naming the file.
void write_sheet_subject(const SheetSubject& subject, const std::vector<bool>& keep,
                         const std::filesystem::path& path);
// The subject read back; its positions point into `positions` (one entry per frame, empty
// where none was stored). Throws InputError naming the file when it is missing or damaged.
SheetSubject read_sheet_subject(const std::filesystem::path& path,
                                std::vector<std::vector<Vec3>>& positions);

// Relative to a shard folder; `row` is a method or "reference".
std::string sheet_subject_path(const std::string& scene, const std::string& animation,
                               const std::string& row);

}  // namespace ccm::reports::detail
