#pragma once
// Private to the kernel's IO: the steps of import_rig_scene (rig_import.cpp), each turning
// one part of an Assimp scene into the suite's types. Split by concept: the node hierarchy
// and bind pose (rig_import_nodes.cpp), the skinned geometry and its weights
// (rig_import_skin.cpp), the clips (rig_import_animation.cpp).
#include <assimp/scene.h>

#include <ccm/core/animation.hpp>
#include <ccm/core/mesh.hpp>
#include <ccm/core/skeleton.hpp>
#include <ccm/core/skin_weights.hpp>
#include <ccm/core/warnings.hpp>
#include <ccm/io/rig_import.hpp>
#include <map>
#include <string>
#include <vector>

namespace ccm::detail {

// One mesh of the file as a node places it.
struct MeshUse {
  const aiNode* node = nullptr;
  const aiMesh* mesh = nullptr;
};

// How messages name a mesh: its name, or the node that carries an unnamed one.
std::string mesh_label(const aiMesh* mesh, const aiNode* node);

// The meshes the rig is made of: those called `mesh_name` (all when empty), without the
// empty ones and those of points or lines only (counted). Throws InputError naming `source`
// when none is left.
std::vector<MeshUse> choose_meshes(const aiScene& scene, const std::string& mesh_name,
                                   const std::string& source, WarningLog* warnings);

// The file's node hierarchy reduced to the nodes the rig needs (bones, nodes carrying the
// chosen meshes, and their ancestors), in pre-order so that every parent precedes its child.
struct NodeTable {
  std::vector<const aiNode*> nodes;  // skeleton bone i is nodes[i]
  std::vector<int> parent;
  std::map<const aiNode*, int> index;

  std::size_t size() const { return nodes.size(); }
};

// Counts a "bone_without_node" warning for each bone that no node of the hierarchy carries.
NodeTable collect_rig_nodes(const aiScene& scene, const std::vector<MeshUse>& meshes,
                            const std::string& source, WarningLog* warnings);

// The node that moves a bone's vertices: its own, or the mesh's (a bone without a node).
const aiNode* bone_node(const aiScene& scene, const aiBone* bone, const aiNode* mesh_node);

// A node's transform in the file's world, from its rest hierarchy.
Affine global_rest(const aiNode* node);

// A translation multiplied by the import's scale.
Affine scaled(const Affine& a, double scale);

// The bind pose of every node of the table.
struct RigBind {
  std::vector<Affine> world;  // unscaled, in the file's units
  std::vector<Bone> bones;    // names, parents and scaled local binds
};

// From the offset matrices where the file has them (they are the true bind), else from the
// rest hierarchy relative to the parent's bind. Throws InputError on a singular offset
// matrix; counts "bind_mismatch" when meshes disagree on a bone's bind.
RigBind read_bind(const aiScene& scene, const std::vector<MeshUse>& meshes, const NodeTable& table,
                  double scale, const std::string& source, WarningLog* warnings);

// The chosen meshes merged into one, in world space and scaled, with each vertex's
// influences (indices into the table).
struct SkinnedGeometry {
  Mesh mesh;
  std::vector<std::vector<Influence>> influences;
};

// Welds coincident vertices whose influences agree (when options.weld_vertices), drops
// collapsed and zero-area triangles, and counts what it drops or skips. Throws InputError
// naming `source` on an index past a mesh's vertices or when no triangle is left.
SkinnedGeometry convert_skinned_geometry(const aiScene& scene, const std::vector<MeshUse>& meshes,
                                         const NodeTable& table, const RigImportOptions& options,
                                         const std::string& source, WarningLog* warnings);

// The file's clips sampled at options.frame_rate as poses of the table's skeleton. Throws
// InputError naming `source` on a clip too long to sample or a non-finite key.
std::vector<Animation> convert_animations(const aiScene& scene, const NodeTable& table,
                                          const RigBind& bind, const RigImportOptions& options,
                                          const std::string& source);

}  // namespace ccm::detail
