#pragma once
// The data of the 3D viewer for one scene x animation: triangles, and per method (and the
// reference) the positions of every frame quantised to 16 bits over the animation's box, with
// the self-intersecting faces of every frame. Written as a script that registers itself in
// window.ccmViewerData, so index.html opened from disk can load it (a <script> element may read
// a local file; fetch() may not). (internal)
#include <ccm/core/mesh.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "sheet_views.hpp"

namespace ccm::reports::detail {

// Above this many position values (frames x rows x vertices x 3) only the sheets' columns go
// into the viewer, so a million-vertex rig does not write a gigabyte of script.
inline constexpr std::size_t kViewerFullValueLimit = 24'000'000;

// Writes `path` (atomically). `key` is "scene/animation"; `frames` the frames to include
// (indices into the subjects' per-frame arrays) with their labels.
void write_viewer_data(const std::filesystem::path& path, const std::string& key, const Mesh& bind,
                       const std::vector<SheetSubject>& subjects,
                       const std::vector<std::size_t>& frames,
                       const std::vector<std::string>& labels);

}  // namespace ccm::reports::detail
