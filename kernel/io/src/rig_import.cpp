// import_rig_scene: refuse what Assimp is known not to survive, then, in a child process
// (child_process_call.hpp), read the file and convert its parts (rig_import_steps.hpp) into a
// scene that comes back as bytes (import_result_wire.hpp).
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <ccm/core/errors.hpp>
#include <ccm/io/rig_import.hpp>
#include <cmath>

#include "child_process_call.hpp"
#include "collada_file_check.hpp"
#include "gltf_file_check.hpp"
#include "import_result_wire.hpp"
#include "mesh_file_check.hpp"
#include "rig_import_steps.hpp"

namespace ccm {
namespace fs = std::filesystem;

namespace {

void check_import_request(const fs::path& file, const RigImportOptions& options) {
  const std::string source = file.string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(fmt::format("{}: no such file", source));
  if (!(options.frame_rate > 0.0) || !std::isfinite(options.frame_rate))
    throw InputError(fmt::format("{}: frame rate must be positive", source));
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw InputError(fmt::format("{}: scale must be positive", source));
  if (!(options.child_time_limit_s > 0.0) || !std::isfinite(options.child_time_limit_s))
    throw InputError(fmt::format("{}: the importer's time limit must be positive", source));
}

// Triangulate, and split point/line primitives off so that they can be skipped. Vertex
// welding is done by the import, where the skinning is known.
constexpr unsigned kAssimpFlags = aiProcess_Triangulate | aiProcess_SortByPType;

// Assimp trusts what a file declares; these refuse, with a message naming the problem, files
// it would allocate for without bound, read out of bounds or abort the process on. What they
// do not know still only costs the child process.
void reject_files_assimp_cannot_survive(const fs::path& file) {
  // OBJ, OFF, PLY and STL headers are checked against the file's size before Assimp
  // allocates for the counts they declare.
  detail::check_mesh_file(file);
  // Collada arrays and index lists likewise (Assimp sizes buffers from them).
  detail::check_collada_file(file);
  // glTF accessors and buffer views must fit their buffers (Assimp copies past them).
  detail::check_gltf_file(file);
}

// The scene lives as long as the importer: the caller keeps the importer.
const aiScene& read_with_assimp(const fs::path& file, Assimp::Importer& importer) {
  const std::string source = file.string();
  const aiScene* scene = importer.ReadFile(source, kAssimpFlags);
  if (!scene)
    throw InputError(
        fmt::format("{}: Assimp cannot read it: {}", source, importer.GetErrorString()));
  if (!scene->mRootNode)
    throw InputError(fmt::format("{}: the file has no node hierarchy", source));
  return *scene;
}

Skeleton skeleton_of(std::vector<Bone> bones, const std::string& source) {
  try {
    return Skeleton(std::move(bones));
  } catch (const SkeletonError& error) {
    // A NaN in a node or offset matrix: the skeleton names the bone, this names the file.
    throw SkeletonError(fmt::format("{}: {}", source, error.what()));
  }
}

// Assimp's read and the conversion: what runs in the child.
detail::ImportedScene read_and_convert(const fs::path& file, const RigImportOptions& options,
                                       WarningLog* warnings) {
  const std::string source = file.string();
  Assimp::Importer importer;
  const aiScene& ai = read_with_assimp(file, importer);

  const auto meshes = detail::choose_meshes(ai, options.mesh_name, source, warnings);
  const detail::NodeTable nodes = detail::collect_rig_nodes(ai, meshes, source, warnings);
  detail::RigBind bind = detail::read_bind(ai, meshes, nodes, options.scale, source, warnings);
  detail::SkinnedGeometry geometry =
      detail::convert_skinned_geometry(ai, meshes, nodes, options, source, warnings);

  detail::ImportedScene imported;
  Scene& scene = imported.scene;
  scene.name = file.stem().string();
  Rig& rig = scene.rig;
  rig.name = scene.name;
  rig.bind_mesh = std::move(geometry.mesh);
  rig.skeleton = skeleton_of(bind.bones, source);
  rig.weights =
      SkinWeights::from_lists(geometry.influences, nodes.size(), options.weights, source, warnings);
  scene.animations = detail::convert_animations(ai, nodes, bind, options, source);
  imported.influences = std::move(geometry.influences);
  return imported;
}

}  // namespace

Scene import_rig_scene(const fs::path& file, const RigImportOptions& options,
                       WarningLog* warnings) {
  check_import_request(file, options);
  reject_files_assimp_cannot_survive(file);
  if (!options.isolate) return read_and_convert(file, options, warnings).scene;
  const std::string source = file.string();
  const detail::ChildLimits limits{.memory_mib = options.child_memory_limit_mib,
                                   .time_s = options.child_time_limit_s};
  const std::string memory_note =
      fmt::format(" (limit: {} MiB more than the process had)", limits.memory_mib);
  const std::string outcome = detail::call_in_child_process(file, limits, [&] {
    return detail::encode_import_outcome(
        [&](WarningLog* log) { return read_and_convert(file, options, log); }, source, memory_note);
  });
  return detail::decode_import_outcome(outcome, source, warnings);
}

Scene import_and_complete_rig(const fs::path& file, const RigImportOptions& import_options,
                              const RiggingOptions& rigging_options, WarningLog* warnings) {
  Scene scene = import_rig_scene(file, import_options, warnings);
  complete_rig(scene, rigging_options, file.string(), warnings);
  return scene;
}

}  // namespace ccm
