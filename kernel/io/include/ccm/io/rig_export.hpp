#pragma once
// Writing rigs and deformed frames so that an artist can load them next to the original.
#include <ccm/core/mesh.hpp>
#include <ccm/core/scene.hpp>
#include <ccm/util/atomic_file.hpp>
#include <filesystem>
#include <string>

namespace ccm {

// One deformed frame as a static mesh. The format follows the extension: .gltf / .glb (glTF
// 2.0 through Assimp), .ply / .obj / .off / .stl (OpenMesh). Written atomically (a .gltf's
// .bin beside it is moved into place first). Throws InputError naming the file.
void export_frame(const std::filesystem::path& file, const Mesh& frame, Overwrite overwrite);

// A whole rig with its skinning and animations through an Assimp exporter: .gltf / .glb
// (glTF 2.0), .dae (Collada; one clip only, Assimp 5.2's writer reuses ids across clips) or
// .fbx (ASCII FBX: Assimp 5.2 cannot read back its own binary FBX). Clips are written with
// one key per frame at `frame_rate`. Throws InputError naming the file on another format.
// Written atomically; an existing file is replaced only with Overwrite::kYes.
void export_rig_scene(const std::filesystem::path& file, const Scene& scene, Overwrite overwrite,
                      double frame_rate = 30.0);

}  // namespace ccm
