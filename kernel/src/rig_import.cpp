#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <ccm/kernel/errors.hpp>
#include <ccm/kernel/rig_import.hpp>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>

#include "assimp_conversion.hpp"
#include "collada_file_check.hpp"
#include "gltf_file_check.hpp"
#include "isolated_import_probe.hpp"
#include "mesh_file_check.hpp"

namespace ccm {
namespace fs = std::filesystem;

namespace {

// The file's node hierarchy reduced to the nodes the rig needs (bones, nodes carrying the
// chosen meshes, and their ancestors), in pre-order so that every parent precedes its child.
struct NodeTable {
  std::vector<const aiNode*> nodes;  // skeleton bone i is nodes[i]
  std::vector<int> parent;
  std::map<const aiNode*, int> index;
};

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

Affine global_rest(const aiNode* node) {
  Affine g = detail::to_affine(node->mTransformation);
  for (const aiNode* p = node->mParent; p; p = p->mParent)
    g = detail::to_affine(p->mTransformation) * g;
  return g;
}

struct MeshUse {
  const aiNode* node = nullptr;
  const aiMesh* mesh = nullptr;
};

void collect_mesh_uses(const aiScene* scene, const aiNode* node, std::vector<MeshUse>& uses) {
  for (unsigned k = 0; k < node->mNumMeshes; ++k)
    if (node->mMeshes[k] < scene->mNumMeshes)
      uses.push_back({node, scene->mMeshes[node->mMeshes[k]]});
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect_mesh_uses(scene, node->mChildren[c], uses);
}

std::string mesh_label(const aiMesh* mesh, const aiNode* node) {
  if (mesh->mName.length > 0) return fmt::format("'{}'", mesh->mName.C_Str());
  return fmt::format("(unnamed mesh on node '{}')", node->mName.C_Str());
}

// Keys of one channel sampled at `ticks` as the formats intend: positions and scales
// interpolated linearly, rotations spherically; held constant outside the keyed range.
template <typename Key, typename Value, typename Lerp>
Value sample_keys(const Key* keys, unsigned count, double ticks, Value fallback, Lerp lerp) {
  if (count == 0) return fallback;
  if (ticks <= keys[0].mTime) return keys[0].mValue;
  if (ticks >= keys[count - 1].mTime) return keys[count - 1].mValue;
  const Key* upper = std::upper_bound(keys, keys + count, ticks,
                                      [](double t, const Key& k) { return t < k.mTime; });
  const Key* lower = upper - 1;
  const double span = upper->mTime - lower->mTime;
  const double f = span > 0.0 ? (ticks - lower->mTime) / span : 0.0;
  return lerp(lower->mValue, upper->mValue, f);
}

Affine sample_channel(const aiNodeAnim& ch, double ticks, const Affine& rest) {
  Eigen::Matrix3d rest_rotation, rest_scaling;
  rest.computeRotationScaling(&rest_rotation, &rest_scaling);
  const auto lerp_vec = [](const aiVector3D& a, const aiVector3D& b, double f) {
    return aiVector3D(static_cast<ai_real>(a.x + (b.x - a.x) * f),
                      static_cast<ai_real>(a.y + (b.y - a.y) * f),
                      static_cast<ai_real>(a.z + (b.z - a.z) * f));
  };
  const auto slerp = [](const aiQuaternion& a, const aiQuaternion& b, double f) {
    return detail::to_ai_quaternion(
        detail::to_quat(a).normalized().slerp(f, detail::to_quat(b).normalized()));
  };
  const Vec3 t = detail::to_vec3(sample_keys(ch.mPositionKeys, ch.mNumPositionKeys, ticks,
                                             detail::to_ai_vector(rest.translation()), lerp_vec));
  const Quat r = detail::to_quat(sample_keys(ch.mRotationKeys, ch.mNumRotationKeys, ticks,
                                             detail::to_ai_quaternion(Quat(rest_rotation)), slerp))
                     .normalized();
  const Vec3 s =
      detail::to_vec3(sample_keys(ch.mScalingKeys, ch.mNumScalingKeys, ticks,
                                  detail::to_ai_vector(rest_scaling.diagonal()), lerp_vec));
  Affine a = Affine::Identity();
  a.translate(t);
  a.rotate(r);
  a.scale(s);
  return a;
}

Affine scaled(const Affine& a, double scale) {
  Affine out = a;
  out.translation() *= scale;
  return out;
}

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

bool same_influences(const std::vector<Influence>& a, const std::vector<Influence>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].bone != b[k].bone || std::abs(a[k].weight - b[k].weight) > 1e-6) return false;
  return true;
}

}  // namespace

Scene import_rig_scene(const fs::path& file, const RigImportOptions& options,
                       WarningLog* warnings) {
  const std::string source = file.string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(fmt::format("{}: no such file", source));
  if (!(options.frame_rate > 0.0) || !std::isfinite(options.frame_rate))
    throw InputError(fmt::format("{}: frame rate must be positive", source));
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw InputError(fmt::format("{}: scale must be positive", source));
  // OBJ, OFF, PLY and STL headers are checked against the file's size before Assimp
  // allocates for the counts they declare.
  detail::check_mesh_file(file);
  // Collada arrays and index lists likewise (Assimp sizes buffers from them).
  detail::check_collada_file(file);
  // glTF accessors and buffer views must fit their buffers (Assimp copies past them).
  detail::check_gltf_file(file);

  // Triangulate, and split point/line primitives off so that they can be skipped. Vertex
  // welding is done below, where the skinning is known.
  const unsigned flags = aiProcess_Triangulate | aiProcess_SortByPType;
  // FBX files Assimp would abort on are refused after a read in a child process.
  detail::probe_fbx_import_in_child(file, flags);
  Assimp::Importer importer;
  const aiScene* ai = importer.ReadFile(source, flags);
  if (!ai)
    throw InputError(
        fmt::format("{}: Assimp cannot read it: {}", source, importer.GetErrorString()));
  if (!ai->mRootNode) throw InputError(fmt::format("{}: the file has no node hierarchy", source));

  // Which meshes, and on which nodes.
  std::vector<MeshUse> uses;
  collect_mesh_uses(ai, ai->mRootNode, uses);
  if (!options.mesh_name.empty()) {
    std::vector<MeshUse> chosen;
    std::string available;
    for (const MeshUse& u : uses) {
      const std::string label = mesh_label(u.mesh, u.node);
      if (options.mesh_name == u.mesh->mName.C_Str() || options.mesh_name == u.node->mName.C_Str())
        chosen.push_back(u);
      available += (available.empty() ? "" : ", ") + label;
    }
    if (chosen.empty())
      throw InputError(fmt::format("{}: no mesh called '{}' (the file has: {})", source,
                                   options.mesh_name, available.empty() ? "no meshes" : available));
    uses = std::move(chosen);
  }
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

  // Bones: an aiBone names a node of the hierarchy. One that no node carries (X files
  // exported by some tools name such bones) has nothing to move it: its vertices stay static
  // under the mesh's own node, as other importers treat them, with a counted warning.
  std::map<const aiNode*, bool> needed;
  for (const MeshUse& u : usable) {
    mark_with_ancestors(u.node, needed);
    for (unsigned b = 0; b < u.mesh->mNumBones; ++b) {
      const aiBone* bone = u.mesh->mBones[b];
      const aiNode* node = ai->mRootNode->FindNode(bone->mName);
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
  // The node that moves a bone's vertices: its own, or the mesh's (a bone without a node).
  const auto bone_node = [&](const aiBone* bone, const aiNode* mesh_node) {
    const aiNode* node = ai->mRootNode->FindNode(bone->mName);
    return node ? node : mesh_node;
  };
  NodeTable table;
  collect_needed(ai->mRootNode, -1, needed, table);
  const std::size_t bone_count = table.nodes.size();

  // World bind transforms: from the offset matrices where the file has them (they are the
  // true bind), else from the rest hierarchy relative to the parent's bind.
  std::vector<Affine> world_bind(bone_count, Affine::Identity());
  std::vector<bool> bind_from_offset(bone_count, false);
  for (const MeshUse& u : usable) {
    const Affine mesh_global = global_rest(u.node);
    for (unsigned b = 0; b < u.mesh->mNumBones; ++b) {
      const aiBone* bone = u.mesh->mBones[b];
      // A bone without a node has no bind of its own: the mesh's node keeps its rest one.
      if (!ai->mRootNode->FindNode(bone->mName)) continue;
      const int i = table.index.at(ai->mRootNode->FindNode(bone->mName));
      const Affine offset = detail::to_affine(bone->mOffsetMatrix);
      if (std::abs(offset.linear().determinant()) < 1e-12)
        throw InputError(
            fmt::format("{}: bone '{}': singular offset matrix", source, bone->mName.C_Str()));
      const Affine bind = mesh_global * offset.inverse();
      if (!bind_from_offset[i]) {
        world_bind[i] = bind;
        bind_from_offset[i] = true;
      } else if (!bind.matrix().isApprox(world_bind[i].matrix(), 1e-4) && warnings) {
        warnings->add("bind_mismatch",
                      fmt::format("{}: bone '{}': meshes disagree on its bind matrix; the first "
                                  "mesh's is used",
                                  source, bone->mName.C_Str()));
      }
    }
  }
  std::vector<Bone> bones(bone_count);
  for (std::size_t i = 0; i < bone_count; ++i) {
    const aiNode* node = table.nodes[i];
    const int p = table.parent[i];
    if (!bind_from_offset[i])
      world_bind[i] =
          (p < 0 ? Affine::Identity() : world_bind[p]) * detail::to_affine(node->mTransformation);
    bones[i].name = node->mName.length > 0 ? node->mName.C_Str() : fmt::format("node_{}", i);
    bones[i].parent = p;
    const Affine local = p < 0 ? world_bind[i] : world_bind[p].inverse() * world_bind[i];
    bones[i].local_bind = scaled(local, options.scale);
  }

  // Vertices, influences and triangles of every usable mesh, welded.
  Scene scene;
  scene.name = file.stem().string();
  Rig& rig = scene.rig;
  rig.name = scene.name;
  std::vector<std::vector<Influence>> influences;
  std::unordered_map<WeldKey, std::vector<std::uint32_t>, WeldKeyHash> welded;
  std::size_t unweighted = 0, degenerate = 0, non_triangles = 0;
  for (const MeshUse& u : usable) {
    const aiMesh* m = u.mesh;
    const Affine mesh_global = global_rest(u.node);
    std::vector<std::vector<Influence>> local(m->mNumVertices);
    for (unsigned b = 0; b < m->mNumBones; ++b) {
      const aiBone* bone = m->mBones[b];
      const auto i = static_cast<std::uint32_t>(table.index.at(bone_node(bone, u.node)));
      for (unsigned k = 0; k < bone->mNumWeights; ++k) {
        const aiVertexWeight& w = bone->mWeights[k];
        if (w.mVertexId >= m->mNumVertices)
          throw InputError(fmt::format("{}: mesh {}: bone '{}' weights vertex {} of {}", source,
                                       mesh_label(m, u.node), bone->mName.C_Str(), w.mVertexId,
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
    const auto own_node = static_cast<std::uint32_t>(table.index.at(u.node));
    std::vector<std::uint32_t> remap(m->mNumVertices);
    const bool mirrored = mesh_global.linear().determinant() < 0.0;
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      auto& list = local[v];
      if (list.empty()) {
        // Unskinned meshes (and unweighted vertices) ride rigidly on the node that holds them.
        if (m->mNumBones > 0) ++unweighted;
        list.push_back({own_node, 1.0});
      }
      std::sort(list.begin(), list.end(),
                [](const Influence& a, const Influence& b) { return a.bone < b.bone; });
      const Vec3 p = mesh_global * detail::to_vec3(m->mVertices[v]);
      auto& candidates = welded[WeldKey{p.x(), p.y(), p.z()}];
      std::uint32_t target = static_cast<std::uint32_t>(rig.bind_mesh.positions.size());
      if (options.weld_vertices)
        for (const std::uint32_t c : candidates)
          if (same_influences(influences[c], list)) target = c;
      if (target == rig.bind_mesh.positions.size()) {
        rig.bind_mesh.positions.push_back(p);
        influences.push_back(list);
        candidates.push_back(target);
      }
      remap[v] = target;
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) {
        ++non_triangles;
        continue;
      }
      Triangle t{};
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= m->mNumVertices)
          throw InputError(fmt::format("{}: mesh {}: face {} refers to vertex {} of {}", source,
                                       mesh_label(m, u.node), f, face.mIndices[k],
                                       m->mNumVertices));
        t[k] = remap[face.mIndices[k]];
      }
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
        ++degenerate;
        continue;
      }
      // A mirroring node transform turns the file's outward faces inward: turn them back so
      // that volumes stay positive.
      if (mirrored) std::swap(t[1], t[2]);
      rig.bind_mesh.triangles.push_back(t);
    }
  }
  // Triangles of zero area (collinear corners) have no normal and no angles: dropped with the
  // collapsed ones rather than measured.
  {
    Eigen::AlignedBox3d box;
    for (const Vec3& p : rig.bind_mesh.positions) box.extend(p);
    const double size2 = box.diagonal().squaredNorm();
    const auto& positions = rig.bind_mesh.positions;
    auto& triangles = rig.bind_mesh.triangles;
    const auto kept = std::remove_if(triangles.begin(), triangles.end(), [&](const Triangle& t) {
      const Vec3& a = positions[t[0]];
      return !((positions[t[1]] - a).cross(positions[t[2]] - a).norm() > 1e-14 * size2);
    });
    degenerate += static_cast<std::size_t>(triangles.end() - kept);
    triangles.erase(kept, triangles.end());
  }
  if (warnings) {
    if (unweighted)
      warnings->add("unweighted_vertices", fmt::format("{}: {} skinned vertices had no weight and "
                                                       "follow their mesh's node",
                                                       source, unweighted));
    if (degenerate)
      warnings->add("degenerate_triangles_dropped",
                    fmt::format("{}: {} triangles collapsed when welding or had zero area", source,
                                degenerate));
    if (non_triangles)
      warnings->add("non_triangles_skipped",
                    fmt::format("{}: {} point or line primitives skipped", source, non_triangles));
  }
  if (rig.bind_mesh.triangles.empty())
    throw InputError(fmt::format(
        "{}: no triangle is left in the chosen meshes ({} degenerate or zero-area dropped, {} "
        "point or line primitives skipped)",
        source, degenerate, non_triangles));
  for (Vec3& p : rig.bind_mesh.positions) p *= options.scale;
  validate_mesh(rig.bind_mesh, source);

  try {
    rig.skeleton = Skeleton(bones);
  } catch (const SkeletonError& error) {
    // A NaN in a node or offset matrix: the skeleton names the bone, this names the file.
    throw SkeletonError(fmt::format("{}: {}", source, error.what()));
  }
  rig.weights = SkinWeights::from_lists(influences, bone_count, options.weights, source, warnings);
  rig.joints = estimate_joints(rig.bind_mesh, rig.skeleton, rig.weights);
  std::vector<double> radii;
  for (const Joint& j : rig.joints) radii.push_back(j.bind_radius);
  if (!radii.empty()) {
    std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
    rig.limb_radius = radii[radii.size() / 2];
  } else {
    Eigen::AlignedBox3d box;
    for (const Vec3& p : rig.bind_mesh.positions) box.extend(p);
    rig.limb_radius = 0.5 * box.sizes().minCoeff();
  }
  Eigen::AlignedBox3d bounds;
  for (const Vec3& p : rig.bind_mesh.positions) bounds.extend(p);
  // A radius far below the model's size is a joint on a seam, not a limb: use the size.
  if (!(rig.limb_radius > 1e-6 * bounds.diagonal().norm()))
    rig.limb_radius = std::max(0.05 * bounds.diagonal().norm(), 1e-12);
  rig.layout = build_auto_ccm_layout(rig.bind_mesh, rig.weights, options.layout, source, warnings);

  // Clips, sampled at the frame rate; R_i = L_i^-1 T_i turns the file's local node transform
  // T_i into the suite's pose rotation (W_i = W_p L_i R_i).
  std::vector<Affine> inverse_local(bone_count);
  for (std::size_t i = 0; i < bone_count; ++i)
    inverse_local[i] = (table.parent[i] < 0 ? world_bind[i]
                                            : world_bind[table.parent[i]].inverse() * world_bind[i])
                           .inverse();
  for (unsigned a = 0; a < ai->mNumAnimations; ++a) {
    const aiAnimation* clip = ai->mAnimations[a];
    const double ticks_per_second = clip->mTicksPerSecond > 0.0 ? clip->mTicksPerSecond : 25.0;
    const double duration_s = std::max(0.0, clip->mDuration / ticks_per_second);
    // A corrupt or absurd duration would otherwise mean billions of frames (or, infinite, a
    // loop that never ends): the same bound as a scenario's sweeps.
    constexpr double kMaxClipFrames = 10000.0;
    if (!(duration_s * options.frame_rate <= kMaxClipFrames))
      throw InputError(fmt::format(
          "{}: animation '{}' lasts {:g} s, {:.0f} frames at {:g} frames/s: more than {:.0f}",
          source, clip->mName.C_Str(), duration_s, duration_s * options.frame_rate,
          options.frame_rate, kMaxClipFrames));
    std::vector<const aiNodeAnim*> channel(bone_count, nullptr);
    for (unsigned c = 0; c < clip->mNumChannels; ++c) {
      const aiNodeAnim* ch = clip->mChannels[c];
      const aiNode* node = ai->mRootNode->FindNode(ch->mNodeName);
      if (!node) continue;
      const auto it = table.index.find(node);
      if (it != table.index.end()) channel[it->second] = ch;
    }
    Animation anim;
    anim.name = clip->mName.length > 0 ? clip->mName.C_Str() : fmt::format("clip_{}", a);
    if (scene.find_animation(anim.name)) anim.name = fmt::format("{}_{}", anim.name, a);
    // Key times pass through float in most formats: a frame within 1e-4 of a period of the
    // clip's end is its end, not a reason for one more frame.
    const double slack = 1e-4 / options.frame_rate;
    std::vector<double> times;
    for (int k = 0;; ++k) {
      const double t = k / options.frame_rate;
      if (t > duration_s + slack) break;
      times.push_back(t);
    }
    if (times.back() < duration_s - slack) times.push_back(duration_s);
    for (const double t : times) {
      Frame frame;
      frame.time_s = t;
      frame.pose = Pose::identity(bone_count);
      for (std::size_t i = 0; i < bone_count; ++i) {
        const Affine rest = detail::to_affine(table.nodes[i]->mTransformation);
        const Affine local =
            channel[i] ? sample_channel(*channel[i], t * ticks_per_second, rest) : rest;
        frame.pose.local[i] = scaled(inverse_local[i] * local, options.scale);
        // A NaN key would otherwise surface only when a deformer meets this frame.
        if (!frame.pose.local[i].matrix().allFinite())
          throw InputError(fmt::format(
              "{}: animation '{}' frame {} ({:g} s): bone '{}' has a non-finite transform (a NaN "
              "or infinite key)",
              source, anim.name, anim.frames.size(), t, bones[i].name));
      }
      anim.frames.push_back(std::move(frame));
    }
    scene.animations.push_back(std::move(anim));
  }
  if (scene.animations.empty() && !rig.joints.empty())
    scene.animations.push_back(joint_bend_sweep(rig, options.sweep));
  // Nothing to bend (rigid parts only): the bind pose, so that every method still runs.
  if (scene.animations.empty())
    scene.animations.push_back(Animation{"bind", {Frame{0.0, 0.0, Pose::identity(bone_count)}}});
  validate_rig(rig);
  return scene;
}

}  // namespace ccm
