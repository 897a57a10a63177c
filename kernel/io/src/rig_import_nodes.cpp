// import_rig_scene's walk of the Assimp scene: which meshes, which nodes, and their bind.
#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <cmath>

#include "assimp_conversion.hpp"
#include "rig_import_steps.hpp"

namespace ccm::detail {
namespace {

void collect_mesh_uses(const aiScene& scene, const aiNode* node, std::vector<MeshUse>& uses) {
  for (unsigned k = 0; k < node->mNumMeshes; ++k)
    if (node->mMeshes[k] < scene.mNumMeshes)
      uses.push_back({node, scene.mMeshes[node->mMeshes[k]]});
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect_mesh_uses(scene, node->mChildren[c], uses);
}

// The uses whose mesh or node is called `mesh_name`; throws, listing the meshes, for none.
std::vector<MeshUse> uses_called(const std::vector<MeshUse>& uses, const std::string& mesh_name,
                                 const std::string& source) {
  std::vector<MeshUse> chosen;
  std::string available;
  for (const MeshUse& u : uses) {
    const std::string label = mesh_label(u.mesh, u.node);
    if (mesh_name == u.mesh->mName.C_Str() || mesh_name == u.node->mName.C_Str())
      chosen.push_back(u);
    available += (available.empty() ? "" : ", ") + label;
  }
  if (chosen.empty())
    throw InputError(fmt::format("{}: no mesh called '{}' (the file has: {})", source, mesh_name,
                                 available.empty() ? "no meshes" : available));
  return chosen;
}

void mark_with_ancestors(const aiNode* node, std::map<const aiNode*, bool>& needed) {
  for (; node && !needed[node]; node = node->mParent) needed[node] = true;
}

void collect_needed(const aiNode* node, int parent, const std::map<const aiNode*, bool>& needed,
                    NodeTable& table) {
  const auto it = needed.find(node);
  if (it == needed.end() || !it->second) return;
  const int self = static_cast<int>(table.nodes.size());
  table.nodes.push_back(node);
  table.parent.push_back(parent);
  table.index[node] = self;
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect_needed(node->mChildren[c], self, needed, table);
}

}  // namespace

std::string mesh_label(const aiMesh* mesh, const aiNode* node) {
  if (mesh->mName.length > 0) return fmt::format("'{}'", mesh->mName.C_Str());
  return fmt::format("(unnamed mesh on node '{}')", node->mName.C_Str());
}

std::vector<MeshUse> choose_meshes(const aiScene& scene, const std::string& mesh_name,
                                   const std::string& source, WarningLog* warnings) {
  std::vector<MeshUse> uses;
  collect_mesh_uses(scene, scene.mRootNode, uses);
  if (!mesh_name.empty()) uses = uses_called(uses, mesh_name, source);
  if (uses.empty()) throw InputError(fmt::format("{}: the file has no mesh", source));
  std::vector<MeshUse> usable;
  std::size_t point_or_line_meshes = 0;
  for (const MeshUse& u : uses) {
    if (u.mesh->mNumVertices == 0 || u.mesh->mNumFaces == 0) {
      if (warnings)
        warnings->add("empty_mesh_skipped",
                      fmt::format("{}: mesh {} is empty", source, mesh_label(u.mesh, u.node)));
      continue;
    }
    if (!(u.mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) {
      ++point_or_line_meshes;
      if (warnings)
        warnings->add("non_triangle_mesh_skipped",
                      fmt::format("{}: mesh {} has only points or lines", source,
                                  mesh_label(u.mesh, u.node)));
      continue;
    }
    usable.push_back(u);
  }
  if (usable.empty() && point_or_line_meshes == uses.size())
    throw InputError(fmt::format("{}: {} has only points or lines, no triangles", source,
                                 uses.size() == 1
                                     ? "mesh " + mesh_label(uses.front().mesh, uses.front().node)
                                     : fmt::format("each of its {} meshes", uses.size())));
  if (usable.empty())
    throw InputError(fmt::format("{}: mesh {} is empty (no vertices or triangles)", source,
                                 mesh_label(uses.front().mesh, uses.front().node)));
  return usable;
}

NodeTable collect_rig_nodes(const aiScene& scene, const std::vector<MeshUse>& meshes,
                            const std::string& source, WarningLog* warnings) {
  // An aiBone names a node of the hierarchy. One that no node carries (X files exported by
  // some tools name such bones) has nothing to move it: its vertices stay static under the
  // mesh's own node, as other importers treat them, with a counted warning.
  std::map<const aiNode*, bool> needed;
  for (const MeshUse& u : meshes) {
    mark_with_ancestors(u.node, needed);
    for (unsigned b = 0; b < u.mesh->mNumBones; ++b) {
      const aiBone* bone = u.mesh->mBones[b];
      const aiNode* node = scene.mRootNode->FindNode(bone->mName);
      if (!node) {
        if (warnings)
          warnings->add("bone_without_node",
                        fmt::format("{}: mesh {}: bone '{}' is referenced but no node of the "
                                    "hierarchy carries it; its {} weights stay static under the "
                                    "mesh's node '{}'",
                                    source, mesh_label(u.mesh, u.node), bone->mName.C_Str(),
                                    bone->mNumWeights, u.node->mName.C_Str()));
        continue;
      }
      mark_with_ancestors(node, needed);
    }
  }
  NodeTable table;
  collect_needed(scene.mRootNode, -1, needed, table);
  return table;
}

const aiNode* bone_node(const aiScene& scene, const aiBone* bone, const aiNode* mesh_node) {
  const aiNode* node = scene.mRootNode->FindNode(bone->mName);
  return node ? node : mesh_node;
}

Affine global_rest(const aiNode* node) {
  Affine g = to_affine(node->mTransformation);
  for (const aiNode* p = node->mParent; p; p = p->mParent) g = to_affine(p->mTransformation) * g;
  return g;
}

Affine scaled(const Affine& a, double scale) {
  Affine out = a;
  out.translation() *= scale;
  return out;
}

RigBind read_bind(const aiScene& scene, const std::vector<MeshUse>& meshes, const NodeTable& table,
                  double scale, const std::string& source, WarningLog* warnings) {
  const std::size_t bone_count = table.size();
  RigBind bind;
  bind.world.assign(bone_count, Affine::Identity());
  std::vector<bool> bind_from_offset(bone_count, false);
  for (const MeshUse& u : meshes) {
    const Affine mesh_global = global_rest(u.node);
    for (unsigned b = 0; b < u.mesh->mNumBones; ++b) {
      const aiBone* bone = u.mesh->mBones[b];
      // A bone without a node has no bind of its own: the mesh's node keeps its rest one.
      const aiNode* node = scene.mRootNode->FindNode(bone->mName);
      if (!node) continue;
      const int i = table.index.at(node);
      const Affine offset = to_affine(bone->mOffsetMatrix);
      if (std::abs(offset.linear().determinant()) < 1e-12)
        throw InputError(
            fmt::format("{}: bone '{}': singular offset matrix", source, bone->mName.C_Str()));
      const Affine world = mesh_global * offset.inverse();
      if (!bind_from_offset[i]) {
        bind.world[i] = world;
        bind_from_offset[i] = true;
      } else if (!world.matrix().isApprox(bind.world[i].matrix(), 1e-4) && warnings) {
        warnings->add("bind_mismatch",
                      fmt::format("{}: bone '{}': meshes disagree on its bind matrix; the first "
                                  "mesh's is used",
                                  source, bone->mName.C_Str()));
      }
    }
  }
  bind.bones.resize(bone_count);
  for (std::size_t i = 0; i < bone_count; ++i) {
    const aiNode* node = table.nodes[i];
    const int p = table.parent[i];
    if (!bind_from_offset[i])
      bind.world[i] =
          (p < 0 ? Affine::Identity() : bind.world[p]) * to_affine(node->mTransformation);
    Bone& bone = bind.bones[i];
    bone.name = node->mName.length > 0 ? node->mName.C_Str() : fmt::format("node_{}", i);
    bone.parent = p;
    const Affine local = p < 0 ? bind.world[i] : bind.world[p].inverse() * bind.world[i];
    bone.local_bind = scaled(local, scale);
  }
  return bind;
}

}  // namespace ccm::detail
