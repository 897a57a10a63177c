#pragma once
// Atomic output: every file the suite writes goes to a temporary name beside its target and
// is renamed into place only when complete, so a crash never leaves a half file that looks
// whole. Existing files are replaced only when the caller says so.
#include <filesystem>
#include <functional>
#include <string_view>

namespace ccm {

// Whether a writer may replace an existing file. Every writer of the suite takes one, with no
// default: the caller decides, in view, at every call.
enum class Overwrite { kNo, kYes };
// A command's --force flag as an Overwrite.
constexpr Overwrite overwrite_if(bool force) {
  return force ? Overwrite::kYes : Overwrite::kNo;
}

// Calls `write(temporary_path)`; the temporary keeps the target's extension (writers such
// as OpenMesh and OpenImageIO choose the format by it). Throws InputError naming `target`
// when it exists and `overwrite` is kNo, when its folder cannot be created or written, or
// when `write` throws (the temporary is removed first).
void write_atomically(const std::filesystem::path& target, Overwrite overwrite,
                      const std::function<void(const std::filesystem::path&)>& write);

// Convenience for text and binary blobs.
void write_text_atomically(const std::filesystem::path& target, std::string_view contents,
                           Overwrite overwrite);

}  // namespace ccm
