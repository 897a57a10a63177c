// import_rig_scene's geometry: the chosen meshes merged in world space, their per-bone weight
// lists turned into per-vertex influences, coincident vertices welded where the skinning
// agrees, and the triangles nothing can be measured on dropped.
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "assimp_conversion.hpp"
#include "rig_import_steps.hpp"

namespace ccm::detail {
namespace {

// Coincident vertices are welded only when their influences agree, so that a seam the file
// split for skinning reasons stays split while one split for UVs or normals is closed.
struct WeldKey {
  double x, y, z;
  bool operator==(const WeldKey&) const = default;
};
struct WeldKeyHash {
  std::size_t operator()(const WeldKey& k) const {
    std::size_t h = 0;
    for (const double c : {k.x, k.y, k.z}) {
      std::uint64_t bits;
      const double v = c == 0.0 ? 0.0 : c;  // -0 and +0 weld
      std::memcpy(&bits, &v, sizeof bits);
      h = h * 1000003u ^ std::hash<std::uint64_t>{}(bits);
    }
    return h;
  }
};
using WeldCandidates = std::unordered_map<WeldKey, std::vector<std::uint32_t>, WeldKeyHash>;

bool same_influences(const std::vector<Influence>& a, const std::vector<Influence>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].bone != b[k].bone || std::abs(a[k].weight - b[k].weight) > 1e-6) return false;
  return true;
}

// What was skipped or dropped on the way, counted once per import.
struct DroppedParts {
  std::size_t unweighted = 0, degenerate = 0, non_triangles = 0;
};

// Assimp's per-bone weight lists of one mesh as per-vertex influences (a bone listed twice for
// a vertex adds up; zero weights are left out).
std::vector<std::vector<Influence>> mesh_influences(const aiScene& scene, const MeshUse& use,
                                                    const NodeTable& table,
                                                    const std::string& source) {
  const aiMesh* m = use.mesh;
  std::vector<std::vector<Influence>> local(m->mNumVertices);
  for (unsigned b = 0; b < m->mNumBones; ++b) {
    const aiBone* bone = m->mBones[b];
    const auto i = static_cast<std::uint32_t>(table.index.at(bone_node(scene, bone, use.node)));
    for (unsigned k = 0; k < bone->mNumWeights; ++k) {
      const aiVertexWeight& w = bone->mWeights[k];
      if (w.mVertexId >= m->mNumVertices)
        throw InputError(fmt::format("{}: mesh {}: bone '{}' weights vertex {} of {}", source,
                                     mesh_label(m, use.node), bone->mName.C_Str(), w.mVertexId,
                                     m->mNumVertices));
      if (w.mWeight == 0.0f) continue;
      auto& list = local[w.mVertexId];
      const auto same = std::find_if(list.begin(), list.end(),
                                     [&](const Influence& inf) { return inf.bone == i; });
      if (same != list.end())
        same->weight += w.mWeight;
      else
        list.push_back({i, static_cast<double>(w.mWeight)});
    }
  }
  return local;
}

// Appends one mesh's vertices (welded into those already there) and triangles.
void append_mesh(const aiScene& scene, const MeshUse& use, const NodeTable& table,
                 const RigImportOptions& options, const std::string& source, SkinnedGeometry& out,
                 WeldCandidates& welded, DroppedParts& dropped) {
  const aiMesh* m = use.mesh;
  const Affine mesh_global = global_rest(use.node);
  std::vector<std::vector<Influence>> local = mesh_influences(scene, use, table, source);
  const auto own_node = static_cast<std::uint32_t>(table.index.at(use.node));
  std::vector<std::uint32_t> remap(m->mNumVertices);
  const bool mirrored = mesh_global.linear().determinant() < 0.0;
  for (unsigned v = 0; v < m->mNumVertices; ++v) {
    auto& list = local[v];
    if (list.empty()) {
      // Unskinned meshes (and unweighted vertices) ride rigidly on the node that holds them.
      if (m->mNumBones > 0) ++dropped.unweighted;
      list.push_back({own_node, 1.0});
    }
    std::sort(list.begin(), list.end(),
              [](const Influence& a, const Influence& b) { return a.bone < b.bone; });
    const Vec3 p = mesh_global * to_vec3(m->mVertices[v]);
    auto& candidates = welded[WeldKey{p.x(), p.y(), p.z()}];
    std::uint32_t target = static_cast<std::uint32_t>(out.mesh.positions.size());
    if (options.weld_vertices)
      for (const std::uint32_t c : candidates)
        if (same_influences(out.influences[c], list)) target = c;
    if (target == out.mesh.positions.size()) {
      out.mesh.positions.push_back(p);
      out.influences.push_back(list);
      candidates.push_back(target);
    }
    remap[v] = target;
  }
  for (unsigned f = 0; f < m->mNumFaces; ++f) {
    const aiFace& face = m->mFaces[f];
    if (face.mNumIndices != 3) {
      ++dropped.non_triangles;
      continue;
    }
    Triangle t{};
    for (int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= m->mNumVertices)
        throw InputError(fmt::format("{}: mesh {}: face {} refers to vertex {} of {}", source,
                                     mesh_label(m, use.node), f, face.mIndices[k],
                                     m->mNumVertices));
      t[k] = remap[face.mIndices[k]];
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++dropped.degenerate;
      continue;
    }
    // A mirroring node transform turns the file's outward faces inward: turn them back so
    // that volumes stay positive.
    if (mirrored) std::swap(t[1], t[2]);
    out.mesh.triangles.push_back(t);
  }
}

// Triangles of zero area (collinear corners) have no normal and no angles: dropped with the
// collapsed ones rather than measured.
std::size_t drop_zero_area_triangles(Mesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : mesh.positions) box.extend(p);
  const double size2 = box.diagonal().squaredNorm();
  const auto& positions = mesh.positions;
  auto& triangles = mesh.triangles;
  const auto kept = std::remove_if(triangles.begin(), triangles.end(), [&](const Triangle& t) {
    const Vec3& a = positions[t[0]];
    return !((positions[t[1]] - a).cross(positions[t[2]] - a).norm() > 1e-14 * size2);
  });
  const auto count = static_cast<std::size_t>(triangles.end() - kept);
  triangles.erase(kept, triangles.end());
  return count;
}

void count_dropped_parts(const DroppedParts& dropped, const std::string& source,
                         WarningLog* warnings) {
  if (!warnings) return;
  if (dropped.unweighted)
    warnings->add("unweighted_vertices", fmt::format("{}: {} skinned vertices had no weight and "
                                                     "follow their mesh's node",
                                                     source, dropped.unweighted));
  if (dropped.degenerate)
    warnings->add("degenerate_triangles_dropped",
                  fmt::format("{}: {} triangles collapsed when welding or had zero area", source,
                              dropped.degenerate));
  if (dropped.non_triangles)
    warnings->add("non_triangles_skipped", fmt::format("{}: {} point or line primitives skipped",
                                                       source, dropped.non_triangles));
}

}  // namespace

SkinnedGeometry convert_skinned_geometry(const aiScene& scene, const std::vector<MeshUse>& meshes,
                                         const NodeTable& table, const RigImportOptions& options,
                                         const std::string& source, WarningLog* warnings) {
  SkinnedGeometry out;
  WeldCandidates welded;
  DroppedParts dropped;
  for (const MeshUse& use : meshes)
    append_mesh(scene, use, table, options, source, out, welded, dropped);
  dropped.degenerate += drop_zero_area_triangles(out.mesh);
  count_dropped_parts(dropped, source, warnings);
  if (out.mesh.triangles.empty())
    throw InputError(fmt::format(
        "{}: no triangle is left in the chosen meshes ({} degenerate or zero-area dropped, {} "
        "point or line primitives skipped)",
        source, dropped.degenerate, dropped.non_triangles));
  for (Vec3& p : out.mesh.positions) p *= options.scale;
  validate_mesh(out.mesh, source);
  return out;
}

}  // namespace ccm::detail
