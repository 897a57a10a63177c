#pragma once
// Reference shapes on disk, so a nightly pays for the elastic solve once. One file per solved
// pose sequence (an animation, or one sample pose), named by a hash of everything the result
// depends on: the bind mesh, weights, skeleton, joints, limb radius, the whole pose sequence
// (a frame is warm-started from the ones before it), the solver settings and
// ElasticReference::kSolverVersion. Files are written atomically; a file that does not read
// back whole (another version, truncated, other sizes) is a miss and is rewritten.
#include <ccm/core/rig.hpp>
#include <ccm/validators/elastic_reference.hpp>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace ccm::validators {

// 32 hex digits (two independent 64-bit FNV-1a hashes of the inputs).
std::string elastic_cache_key(const Rig& rig, const ElasticOptions& options,
                              std::span<const Pose> poses);

class ReferenceCache {
 public:
  // An empty folder disables the cache (every load misses, store does nothing).
  explicit ReferenceCache(std::filesystem::path folder = {});

  // $XDG_CACHE_HOME/ccm-suite/reference, else $HOME/.cache/ccm-suite/reference, else empty.
  static std::filesystem::path default_folder();

  bool enabled() const { return !folder_.empty(); }
  const std::filesystem::path& folder() const { return folder_; }
  std::filesystem::path path_of(const std::string& key) const;

  // The frames stored under `key`, when the file holds `frame_count` frames of
  // `vertex_count` vertices; nullopt otherwise.
  std::optional<std::vector<ElasticFrame>> load(const std::string& key, std::size_t frame_count,
                                                std::size_t vertex_count) const;
  // Writes atomically. Returns an empty string, or why the file could not be written (the
  // caller counts a warning: a read-only cache must not fail a run).
  std::string store(const std::string& key, const std::vector<ElasticFrame>& frames) const;

 private:
  std::filesystem::path folder_;
};

}  // namespace ccm::validators
