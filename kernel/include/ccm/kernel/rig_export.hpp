#pragma once
// Writing rigs and deformed frames so that an artist can load them next to the original.
#include <ccm/kernel/mesh.hpp>
#include <ccm/kernel/scene.hpp>
#include <filesystem>
#include <string>

namespace ccm {

// One deformed frame as a static mesh. The format follows the extension: .gltf / .glb (glTF
// 2.0 through Assimp), .ply / .obj / .off / .stl (OpenMesh). Written atomically; a .gltf's
// buffer is embedded so that the result is one file. Throws InputError naming the file.
void export_frame(const std::filesystem::path& file, const Mesh& frame, bool overwrite = false);

// A whole rig with its skinning and animations through an Assimp exporter: .gltf / .glb
// (glTF 2.0) or .dae (Collada). Clips are written with one key per frame at `frame_rate`.
// Throws InputError naming the file on a format Assimp cannot write.
void export_rig_scene(const std::filesystem::path& file, const Scene& scene,
                      double frame_rate = 30.0, bool overwrite = false);

}  // namespace ccm
