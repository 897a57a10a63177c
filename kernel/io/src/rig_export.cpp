#include <assimp/scene.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <atomic>
#include <ccm/core/errors.hpp>
#include <ccm/io/mesh_io.hpp>
#include <ccm/io/rig_export.hpp>
#include <ccm/util/atomic_file.hpp>
#include <memory>

#include "assimp_conversion.hpp"

namespace ccm {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

template <typename T>
T** new_pointer_array(std::size_t count) {
  T** array = new T*[count];
  std::fill(array, array + count, nullptr);
  return array;
}

// An aiScene owns everything reachable from it (its destructor deletes the arrays), so the
// parts below are allocated with new and handed over.
aiMesh* to_ai_mesh(const Mesh& mesh, const std::string& name) {
  auto* m = new aiMesh;
  m->mName = aiString(name);
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mMaterialIndex = 0;
  m->mNumVertices = static_cast<unsigned>(mesh.vertex_count());
  m->mVertices = new aiVector3D[mesh.vertex_count()];
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    m->mVertices[v] = detail::to_ai_vector(mesh.positions[v]);
  m->mNumFaces = static_cast<unsigned>(mesh.triangle_count());
  m->mFaces = new aiFace[mesh.triangle_count()];
  for (std::size_t f = 0; f < mesh.triangle_count(); ++f) {
    aiFace& face = m->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) face.mIndices[k] = mesh.triangles[f][k];
  }
  return m;
}

void add_default_material(aiScene& scene) {
  scene.mNumMaterials = 1;
  scene.mMaterials = new_pointer_array<aiMaterial>(1);
  scene.mMaterials[0] = new aiMaterial;
  const aiString name("ccm_default");
  scene.mMaterials[0]->AddProperty(&name, AI_MATKEY_NAME);
}

void set_children(aiNode* parent, const std::vector<aiNode*>& children) {
  if (children.empty()) return;
  parent->mNumChildren = static_cast<unsigned>(children.size());
  parent->mChildren = new_pointer_array<aiNode>(children.size());
  for (std::size_t k = 0; k < children.size(); ++k) {
    parent->mChildren[k] = children[k];
    children[k]->mParent = parent;
  }
}

const char* assimp_format(const fs::path& file, bool with_skin) {
  const std::string ext = lower_extension(file);
  if (ext == ".glb") return "glb2";
  if (ext == ".gltf") return "gltf2";
  if (with_skin && ext == ".dae") return "collada";
  if (with_skin && ext == ".fbx") return "fbxa";
  return nullptr;
}

// Assimp's .gltf writer puts the buffer in a .bin beside the .gltf and names it after the
// .gltf, so a temporary name cannot be renamed afterwards. Export into a private folder with
// the final names, then move the side files first and the .gltf last: a reader that finds
// the .gltf finds its buffer.
void export_with_assimp(const fs::path& file, const aiScene& scene, const char* format,
                        Overwrite ow) {
  Assimp::Exporter exporter;
  const auto run = [&](const fs::path& target) {
    if (exporter.Export(&scene, format, target.string()) != AI_SUCCESS)
      throw InputError(fmt::format("{}: Assimp export ({}) failed: {}", file.string(), format,
                                   exporter.GetErrorString()));
  };
  if (std::string(format) != "gltf2") {
    write_atomically(file, ow, run);
    return;
  }
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  const fs::path folder = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  fs::create_directories(folder, ec);
  const fs::path staging =
      folder / fmt::format(".{}.tmp-{}-{}", file.stem().string(), ::getpid(), counter++);
  fs::create_directories(staging, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot create {}: {}", file.string(), staging.string(), ec.message()));
  // The file system's failures name the file like every other refusal (InputError), rather
  // than escaping as std::filesystem_error.
  const auto move = [&](const fs::path& from, const fs::path& to) {
    std::error_code move_error;
    fs::rename(from, to, move_error);
    if (move_error)
      throw InputError(fmt::format("{}: cannot move {} into place: {}", file.string(),
                                   from.string(), move_error.message()));
  };
  try {
    run(staging / file.filename());
    std::vector<fs::path> side_files;
    std::error_code list_error;
    for (const auto& entry : fs::directory_iterator(staging, list_error))
      if (entry.path().filename() != file.filename()) side_files.push_back(entry.path());
    if (list_error)
      throw InputError(fmt::format("{}: cannot list {}: {}", file.string(), staging.string(),
                                   list_error.message()));
    for (const fs::path& p : side_files)
      write_atomically(folder / p.filename(), ow, [&](const fs::path& tmp) { move(p, tmp); });
    write_atomically(file, ow, [&](const fs::path& tmp) { move(staging / file.filename(), tmp); });
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
  fs::remove_all(staging, ec);
}

// T = translation * rotation * scale, the decomposition every keyframed format stores.
void decompose(const Affine& a, aiVector3D& t, aiQuaternion& r, aiVector3D& s) {
  Eigen::Matrix3d rotation, scaling;
  a.computeRotationScaling(&rotation, &scaling);
  t = detail::to_ai_vector(a.translation());
  r = detail::to_ai_quaternion(Quat(rotation).normalized());
  s = detail::to_ai_vector(scaling.diagonal());
}

}  // namespace

void export_frame(const fs::path& file, const Mesh& frame, Overwrite overwrite) {
  validate_mesh(frame, file.string());
  const char* format = assimp_format(file, false);
  if (!format) {
    write_mesh(file, frame, overwrite);  // OpenMesh: .ply, .obj, .off, .stl
    return;
  }
  aiScene scene;
  add_default_material(scene);
  scene.mNumMeshes = 1;
  scene.mMeshes = new_pointer_array<aiMesh>(1);
  scene.mMeshes[0] = to_ai_mesh(frame, file.stem().string());
  scene.mRootNode = new aiNode("root");
  scene.mRootNode->mNumMeshes = 1;
  scene.mRootNode->mMeshes = new unsigned[1]{0};
  export_with_assimp(file, scene, format, overwrite);
}

void export_rig_scene(const fs::path& file, const Scene& source, Overwrite overwrite,
                      double frame_rate) {
  const char* format = assimp_format(file, true);
  if (!format)
    throw InputError(
        fmt::format("{}: rigs are exported as .gltf, .glb, .dae or .fbx", file.string()));
  if (!(frame_rate > 0.0))
    throw InputError(fmt::format("{}: frame rate must be positive", file.string()));
  // Assimp 5.2's Collada writer gives every clip's sources the same ids, so a reader would
  // play the first clip's keys for all of them: refuse rather than write a wrong file.
  const auto clips_with_frames =
      std::count_if(source.animations.begin(), source.animations.end(),
                    [](const Animation& a) { return !a.frames.empty(); });
  if (std::string(format) == "collada" && clips_with_frames > 1)
    throw InputError(
        fmt::format("{}: a .dae can hold one clip here (Assimp's Collada writer "
                    "reuses ids across clips); this scene has {}",
                    file.string(), clips_with_frames));
  const Rig& rig = source.rig;
  const Skeleton& skeleton = rig.skeleton;
  const std::size_t bones = skeleton.bone_count();
  // Every scene the suite makes has poses of its own skeleton: a pose short of a bone is a
  // bug of the caller, not something a file did.
  for (const Animation& anim : source.animations)
    for (std::size_t k = 0; k < anim.frames.size(); ++k)
      if (anim.frames[k].pose.local.size() < bones)
        throw LogicError(fmt::format(
            "{}: animation '{}' frame {}: pose has {} bone transforms, skeleton has {} bones",
            file.string(), anim.name, k, anim.frames[k].pose.local.size(), bones));

  aiScene scene;
  add_default_material(scene);
  scene.mNumMeshes = 1;
  scene.mMeshes = new_pointer_array<aiMesh>(1);
  aiMesh* mesh = to_ai_mesh(rig.bind_mesh, rig.name + "_mesh");
  scene.mMeshes[0] = mesh;

  // The mesh sits in world space on an identity node, so each bone's offset is B_i^-1.
  std::vector<std::vector<aiVertexWeight>> per_bone(bones);
  for (std::size_t v = 0; v < rig.weights.vertex_count(); ++v)
    for (const Influence& inf : rig.weights.of(v))
      per_bone[inf.bone].emplace_back(static_cast<unsigned>(v), static_cast<ai_real>(inf.weight));
  std::vector<aiBone*> ai_bones;
  for (std::size_t i = 0; i < bones; ++i) {
    if (per_bone[i].empty()) continue;
    auto* b = new aiBone;
    b->mName = aiString(skeleton.bone(i).name);
    b->mOffsetMatrix = detail::to_ai_matrix(skeleton.inverse_world_bind()[i]);
    b->mNumWeights = static_cast<unsigned>(per_bone[i].size());
    b->mWeights = new aiVertexWeight[per_bone[i].size()];
    std::copy(per_bone[i].begin(), per_bone[i].end(), b->mWeights);
    ai_bones.push_back(b);
  }
  if (!ai_bones.empty()) {
    mesh->mNumBones = static_cast<unsigned>(ai_bones.size());
    mesh->mBones = new_pointer_array<aiBone>(ai_bones.size());
    std::copy(ai_bones.begin(), ai_bones.end(), mesh->mBones);
  }

  scene.mRootNode = new aiNode(rig.name + "_root");
  std::vector<aiNode*> nodes(bones);
  std::vector<std::vector<aiNode*>> children(bones);
  std::vector<aiNode*> top;
  auto* mesh_node = new aiNode(rig.name + "_skin");
  mesh_node->mNumMeshes = 1;
  mesh_node->mMeshes = new unsigned[1]{0};
  top.push_back(mesh_node);
  for (std::size_t i = 0; i < bones; ++i) {
    nodes[i] = new aiNode(skeleton.bone(i).name);
    nodes[i]->mTransformation = detail::to_ai_matrix(skeleton.bone(i).local_bind);
    const int p = skeleton.bone(i).parent;
    (p < 0 ? top : children[p]).push_back(nodes[i]);
  }
  for (std::size_t i = 0; i < bones; ++i) set_children(nodes[i], children[i]);
  set_children(scene.mRootNode, top);

  // Clips: one key per frame and bone; the node's local transform is T_i = L_i R_i.
  std::vector<aiAnimation*> clips;
  for (const Animation& anim : source.animations) {
    if (anim.frames.empty()) continue;
    const bool timed = std::any_of(anim.frames.begin(), anim.frames.end(),
                                   [](const Frame& f) { return f.time_s > 0.0; });
    auto* clip = new aiAnimation;
    clip->mName = aiString(anim.name);
    // Key times in seconds with one tick per second: Assimp's Collada writer ignores
    // mTicksPerSecond and writes mTime as seconds, its glTF writer divides by it.
    clip->mTicksPerSecond = 1.0;
    const std::size_t keys = anim.frames.size();
    const auto ticks_of = [&](std::size_t k) {
      return timed ? anim.frames[k].time_s : static_cast<double>(k) / frame_rate;
    };
    clip->mDuration = ticks_of(keys - 1);
    clip->mNumChannels = static_cast<unsigned>(bones);
    clip->mChannels = new_pointer_array<aiNodeAnim>(bones);
    for (std::size_t i = 0; i < bones; ++i) {
      auto* ch = new aiNodeAnim;
      ch->mNodeName = aiString(skeleton.bone(i).name);
      ch->mNumPositionKeys = ch->mNumRotationKeys = ch->mNumScalingKeys =
          static_cast<unsigned>(keys);
      ch->mPositionKeys = new aiVectorKey[keys];
      ch->mRotationKeys = new aiQuatKey[keys];
      ch->mScalingKeys = new aiVectorKey[keys];
      for (std::size_t k = 0; k < keys; ++k) {
        const Affine local = skeleton.bone(i).local_bind * anim.frames[k].pose.local[i];
        aiVector3D t, s;
        aiQuaternion r;
        decompose(local, t, r, s);
        const double ticks = ticks_of(k);
        ch->mPositionKeys[k] = aiVectorKey(ticks, t);
        ch->mRotationKeys[k] = aiQuatKey(ticks, r);
        ch->mScalingKeys[k] = aiVectorKey(ticks, s);
      }
      clip->mChannels[i] = ch;
    }
    clips.push_back(clip);
  }
  if (!clips.empty()) {
    scene.mNumAnimations = static_cast<unsigned>(clips.size());
    scene.mAnimations = new_pointer_array<aiAnimation>(clips.size());
    std::copy(clips.begin(), clips.end(), scene.mAnimations);
  }
  export_with_assimp(file, scene, format, overwrite);
}

}  // namespace ccm
