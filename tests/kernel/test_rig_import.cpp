// Rig import and export through Assimp: round trips of the generated arm (glTF 2.0, binary
// glTF and Collada) against the generated scene under LBS, and the bad-input paths.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/io/mesh_io.hpp>
#include <ccm/io/rig_export.hpp>
#include <ccm/io/rig_import.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>

// The malformed files are made with Assimp itself (its lossless "assbin" dump), so that the
// importer meets exactly the defect under test. ccm_kernel links Assimp; its headers are
// system headers.
#include <assimp/scene.h>
#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace ccm {
namespace {
namespace fs = std::filesystem;

fs::path scratch_folder(const std::string& test) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("ccm-rig-{}-{}", ::getpid(), test);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

ArmParams small_arm() {
  ArmParams p;
  p.rings = 20;
  p.segments = 8;
  p.bend_step_deg = 50.0;   // 0, 50, 100, 150
  p.twist_step_deg = 60.0;  // 0, 60, 120, 180
  return p;
}

std::vector<Vec3> lbs_positions(const Rig& rig, const Pose& pose) {
  std::vector<Vec3> out(rig.bind_mesh.vertex_count());
  LinearBlendSkinning(rig).deform(pose, out);
  return out;
}

// Same vertex positions per frame under LBS as the generated scene, to `tolerance`.
void expect_same_lbs_animation(const Scene& generated, const Scene& imported,
                               const std::string& clip, double tolerance) {
  const Animation* expected = generated.find_animation(clip);
  const Animation* actual = imported.find_animation(clip);
  // Collada readers rename a lone clip after its file-level id; there is no doubt which it is.
  if (!actual && imported.animations.size() == 1 && generated.animations.size() == 1)
    actual = &imported.animations.front();
  ASSERT_NE(expected, nullptr);
  ASSERT_NE(actual, nullptr) << "clip '" << clip << "' lost on the way";
  ASSERT_EQ(actual->frames.size(), expected->frames.size());
  ASSERT_EQ(imported.rig.bind_mesh.vertex_count(), generated.rig.bind_mesh.vertex_count());
  ASSERT_EQ(imported.rig.bind_mesh.triangle_count(), generated.rig.bind_mesh.triangle_count());
  // Readers may reorder vertices (Collada splits them per face corner, the import welds them
  // back in the order faces meet them): pair vertices by bind position, one to one.
  const auto& want_bind = generated.rig.bind_mesh.positions;
  const auto& got_bind = imported.rig.bind_mesh.positions;
  std::vector<std::size_t> partner(want_bind.size());
  std::vector<bool> taken(got_bind.size(), false);
  for (std::size_t v = 0; v < want_bind.size(); ++v) {
    std::size_t best = 0;
    for (std::size_t u = 1; u < got_bind.size(); ++u)
      if ((got_bind[u] - want_bind[v]).squaredNorm() <
          (got_bind[best] - want_bind[v]).squaredNorm())
        best = u;
    ASSERT_LT((got_bind[best] - want_bind[v]).norm(), tolerance) << "vertex " << v;
    ASSERT_FALSE(taken[best]) << "two vertices met one imported vertex";
    taken[best] = true;
    partner[v] = best;
  }
  for (std::size_t f = 0; f < expected->frames.size(); ++f) {
    const auto want = lbs_positions(generated.rig, expected->frames[f].pose);
    const auto got = lbs_positions(imported.rig, actual->frames[f].pose);
    double worst = 0.0;
    for (std::size_t v = 0; v < want.size(); ++v)
      worst = std::max(worst, (want[v] - got[partner[v]]).norm());
    EXPECT_LT(worst, tolerance) << clip << " frame " << f;
  }
}

void round_trip(const std::string& extension, const std::vector<std::string>& clips) {
  const fs::path dir = scratch_folder("roundtrip" + extension.substr(1));
  Scene arm = make_arm_scene(small_arm());
  std::erase_if(arm.animations, [&](const Animation& a) {
    return std::find(clips.begin(), clips.end(), a.name) == clips.end();
  });
  const fs::path file = dir / ("arm" + extension);
  export_rig_scene(file, arm, Overwrite::kNo, 30.0);
  WarningLog warnings;
  const Scene imported = import_rig_scene(file, {}, &warnings);
  EXPECT_EQ(warnings.count("weights_normalised"), 0u);
  // The three arm bones come back by name (plus the file's root and skin nodes).
  for (const Bone& b : arm.rig.skeleton.bones())
    EXPECT_GE(imported.rig.skeleton.find(b.name), 0) << b.name;
  for (const std::string& clip : clips) expect_same_lbs_animation(arm, imported, clip, 1e-5);
  fs::remove_all(dir);
}

const std::vector<std::string> kAllArmClips{"bend", "twist", "bend+twist"};

// A pose short of a bone is the caller's bug, not the file's: LogicError, and no file.
TEST(RigExport, PoseShortOfABoneIsALogicError) {
  const fs::path dir = scratch_folder("shortpose");
  Scene arm = make_arm_scene(small_arm());
  arm.animations.resize(1);
  arm.animations.front().frames.back().pose.local.pop_back();
  EXPECT_THROW(export_rig_scene(dir / "arm.glb", arm, Overwrite::kNo), LogicError);
  EXPECT_FALSE(fs::exists(dir / "arm.glb"));
  fs::remove_all(dir);
}

TEST(RigImport, GltfRoundTripReproducesGeneratedArmUnderLbs) {
  round_trip(".gltf", kAllArmClips);
}
TEST(RigImport, BinaryGltfRoundTripReproducesGeneratedArmUnderLbs) {
  round_trip(".glb", kAllArmClips);
}
// Collada is the second skin-carrying format Assimp 5.2 writes; its writer holds one clip.
TEST(RigImport, ColladaRoundTripReproducesGeneratedArmUnderLbs) {
  round_trip(".dae", {"bend+twist"});
}

// FBX too (Assimp 5.2 writes ASCII FBX that it reads back; its binary FBX it cannot).
TEST(RigImport, FbxRoundTripReproducesGeneratedArmUnderLbs) {
  round_trip(".fbx", kAllArmClips);
}

TEST(RigExport, ColladaWithSeveralClipsIsRefused) {
  const fs::path dir = scratch_folder("daeclips");
  EXPECT_THROW(export_rig_scene(dir / "arm.dae", make_arm_scene(small_arm()), Overwrite::kNo),
               InputError);
  EXPECT_FALSE(fs::exists(dir / "arm.dae"));
  fs::remove_all(dir);
}

TEST(RigImport, ImportedCylinderHasTheGeneratorsJoint) {
  const fs::path dir = scratch_folder("joint");
  CylinderParams p;
  p.rings = 16;
  p.segments = 12;
  p.blend_half_width = 0.5;
  const Scene cylinder = make_cylinder_scene(p);
  export_rig_scene(dir / "cylinder.glb", cylinder, Overwrite::kNo);
  const Scene imported = import_and_complete_rig(dir / "cylinder.glb");
  ASSERT_EQ(imported.rig.joints.size(), 1u);
  const Joint& j = imported.rig.joints.front();
  EXPECT_EQ(j.name, "lower");
  EXPECT_LT((j.centre - cylinder.rig.joints.front().centre).norm(), 1e-6);
  EXPECT_GT(j.limb_axis.x(), 0.99);
  // The nearest surface point lies on a flat facet between two segments: r cos(pi / S).
  EXPECT_NEAR(j.bind_radius, p.radius * std::cos(M_PI / p.segments), 1e-5);
  // The blended rings' extent, but never less than the bind radius.
  EXPECT_GE(j.region_half_width, j.bind_radius);
  EXPECT_LE(j.region_half_width, std::max(p.blend_half_width, j.bind_radius) + 1e-9);
  fs::remove_all(dir);
}

TEST(RigImport, FileWithoutClipGetsABendSweepLikeTheGenerator) {
  const fs::path dir = scratch_folder("sweep");
  CylinderParams p;
  p.rings = 16;
  p.segments = 12;
  Scene cylinder = make_cylinder_scene(p);
  const Animation bend = cylinder.animations.front();
  cylinder.animations.clear();
  export_rig_scene(dir / "static.glb", cylinder, Overwrite::kNo);
  RiggingOptions rigging;
  rigging.sweep.last_deg = 90.0;
  rigging.sweep.step_deg = 30.0;
  const Scene imported = import_and_complete_rig(dir / "static.glb", {}, rigging);
  ASSERT_EQ(imported.animations.size(), 1u);
  const Animation& sweep = imported.animations.front();
  ASSERT_EQ(sweep.frames.size(), 4u);  // 0, 30, 60, 90
  for (std::size_t f = 0; f < sweep.frames.size(); ++f) {
    EXPECT_DOUBLE_EQ(sweep.frames[f].angle_deg, bend.frames[3 * f].angle_deg);
    const auto want = lbs_positions(cylinder.rig, bend.frames[3 * f].pose);
    const auto got = lbs_positions(imported.rig, sweep.frames[f].pose);
    for (std::size_t v = 0; v < want.size(); ++v) ASSERT_LT((want[v] - got[v]).norm(), 1e-5) << f;
  }
  fs::remove_all(dir);
}

TEST(RigImport, ScaleMultipliesPositionsAndMotion) {
  const fs::path dir = scratch_folder("scale");
  const Scene arm = make_arm_scene(small_arm());
  export_rig_scene(dir / "arm.glb", arm, Overwrite::kNo);
  RigImportOptions options;
  options.scale = 0.01;
  const Scene imported = import_rig_scene(dir / "arm.glb", options);
  const Animation& clip = *imported.find_animation("bend");
  const Animation& want = *arm.find_animation("bend");
  const auto a = lbs_positions(arm.rig, want.frames.back().pose);
  const auto b = lbs_positions(imported.rig, clip.frames.back().pose);
  for (std::size_t v = 0; v < a.size(); ++v) ASSERT_LT((0.01 * a[v] - b[v]).norm(), 1e-7);
  fs::remove_all(dir);
}

// ---- Hand-made scenes for the bad-input paths ------------------------------------------

// A two-bone strip of four triangles; `weight_scale` multiplies every weight, `ghost_bone`
// renames the second bone so that no node carries it, `empty` drops all geometry.
struct StripDefects {
  float weight_scale = 1.0f;
  bool ghost_bone = false;
  bool empty = false;
  // Extras that are not defects: a clip on the tip bone (two keys, 1 s apart, in ticks of
  // 1/10 s), and a second, unskinned triangle hanging on the tip bone's node.
  bool clip = false;
  bool static_part = false;
  // Numeric faults: a NaN rotation key in the clip, a NaN in the tip bone's offset matrix,
  // and a tip bone of zero length (its node and bind at the root's origin).
  bool nan_key = false;
  bool nan_offset = false;
  bool zero_length_tip = false;
};

fs::path write_strip(const fs::path& file, const StripDefects& d) {
  aiScene scene;
  scene.mNumMaterials = 1;
  scene.mMaterials = new aiMaterial* [1] { new aiMaterial };
  auto* mesh = new aiMesh;
  mesh->mName = aiString("strip");
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  if (!d.empty) {
    mesh->mNumVertices = 6;
    mesh->mVertices = new aiVector3D[6];
    for (unsigned i = 0; i < 3; ++i) {
      mesh->mVertices[2 * i] = aiVector3D(static_cast<float>(i), 0, 0);
      mesh->mVertices[2 * i + 1] = aiVector3D(static_cast<float>(i), 1, 0);
    }
    mesh->mNumFaces = 4;
    mesh->mFaces = new aiFace[4];
    const unsigned tri[4][3] = {{0, 2, 1}, {1, 2, 3}, {2, 4, 3}, {3, 4, 5}};
    for (int f = 0; f < 4; ++f) {
      mesh->mFaces[f].mNumIndices = 3;
      mesh->mFaces[f].mIndices = new unsigned[3]{tri[f][0], tri[f][1], tri[f][2]};
    }
    mesh->mNumBones = 2;
    mesh->mBones = new aiBone*[2];
    for (unsigned b = 0; b < 2; ++b) {
      auto* bone = new aiBone;
      bone->mName = aiString(b == 0 ? "root_bone" : (d.ghost_bone ? "ghost" : "tip_bone"));
      bone->mOffsetMatrix = aiMatrix4x4();
      if (b == 1 && !d.zero_length_tip)
        bone->mOffsetMatrix.a4 = -1.0f;  // the tip bone's bind origin is x = 1
      if (b == 1 && d.nan_offset) bone->mOffsetMatrix.b4 = std::nanf("");
      // Vertices 0,1 belong to the root, 4,5 to the tip, 2,3 are blended half and half.
      bone->mNumWeights = 4;
      bone->mWeights = new aiVertexWeight[4];
      const unsigned firsts[2] = {0, 2};
      for (unsigned k = 0; k < 4; ++k) {
        const unsigned v = firsts[b] + k;
        const bool blended = v == 2 || v == 3;
        bone->mWeights[k] = aiVertexWeight(v, (blended ? 0.5f : 1.0f) * d.weight_scale);
      }
      mesh->mBones[b] = bone;
    }
  }
  scene.mNumMeshes = 1;
  scene.mMeshes = new aiMesh* [1] { mesh };
  scene.mRootNode = new aiNode("scene");
  auto* mesh_node = new aiNode("strip_node");
  mesh_node->mNumMeshes = 1;
  mesh_node->mMeshes = new unsigned[1]{0};
  auto* root_bone = new aiNode("root_bone");
  auto* tip_bone = new aiNode("tip_bone");
  tip_bone->mTransformation.a4 = d.zero_length_tip ? 0.0f : 1.0f;
  root_bone->mNumChildren = 1;
  root_bone->mChildren = new aiNode* [1] { tip_bone };
  tip_bone->mParent = root_bone;
  scene.mRootNode->mNumChildren = 2;
  scene.mRootNode->mChildren = new aiNode* [2] { mesh_node, root_bone };
  mesh_node->mParent = root_bone->mParent = scene.mRootNode;
  if (d.static_part) {
    auto* part = new aiMesh;
    part->mName = aiString("badge");
    part->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    part->mNumVertices = 3;
    part->mVertices = new aiVector3D[3]{{0.5f, 0, 1}, {1, 0, 1}, {0.5f, 0.5f, 1}};
    part->mNumFaces = 1;
    part->mFaces = new aiFace[1];
    part->mFaces[0].mNumIndices = 3;
    part->mFaces[0].mIndices = new unsigned[3]{0, 1, 2};
    aiMesh** both = new aiMesh* [2] { scene.mMeshes[0], part };
    delete[] scene.mMeshes;
    scene.mMeshes = both;
    scene.mNumMeshes = 2;
    tip_bone->mNumMeshes = 1;
    tip_bone->mMeshes = new unsigned[1]{1};
  }
  if (d.clip) {
    auto* clip = new aiAnimation;
    clip->mName = aiString("wave");
    clip->mTicksPerSecond = 10.0;
    clip->mDuration = 10.0;
    clip->mNumChannels = 1;
    clip->mChannels = new aiNodeAnim*[1];
    auto* ch = new aiNodeAnim;
    ch->mNodeName = aiString("tip_bone");
    ch->mNumPositionKeys = 2;
    ch->mPositionKeys = new aiVectorKey[2]{{0.0, {1, 0, 0}}, {10.0, {1, 0, 2}}};
    ch->mNumRotationKeys = 2;
    const aiQuaternion quarter(aiVector3D(0, 0, 1), static_cast<float>(M_PI / 2));
    ch->mRotationKeys = new aiQuatKey[2]{{0.0, aiQuaternion()}, {10.0, quarter}};
    if (d.nan_key) ch->mRotationKeys[1].mValue.x = std::nanf("");
    clip->mChannels[0] = ch;
    scene.mNumAnimations = 1;
    scene.mAnimations = new aiAnimation* [1] { clip };
  }
  Assimp::Exporter exporter;
  EXPECT_EQ(exporter.Export(&scene, "assbin", file.string()), AI_SUCCESS)
      << exporter.GetErrorString();
  return file;
}

std::string error_of(const fs::path& file, const RigImportOptions& options = {}) {
  try {
    import_rig_scene(file, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RigImport, HandMadeStripImportsWithItsWeightsAndBind) {
  const fs::path dir = scratch_folder("strip");
  const Scene s = import_and_complete_rig(write_strip(dir / "strip.assbin", {}));
  const Rig& rig = s.rig;
  ASSERT_EQ(rig.bind_mesh.vertex_count(), 6u);
  const int root = rig.skeleton.find("root_bone"), tip = rig.skeleton.find("tip_bone");
  ASSERT_GE(root, 0);
  ASSERT_GE(tip, 0);
  EXPECT_LT((rig.skeleton.world_bind()[tip].translation() - Vec3(1, 0, 0)).norm(), 1e-7);
  EXPECT_EQ(rig.weights.dominant(0).bone, static_cast<std::uint32_t>(root));
  EXPECT_EQ(rig.weights.dominant(5).bone, static_cast<std::uint32_t>(tip));
  EXPECT_EQ(rig.weights.of(2).size(), 2u);
  ASSERT_EQ(rig.joints.size(), 1u);
  EXPECT_EQ(rig.joints[0].child_bone, tip);
  // No clip in the file: the generated bend sweep rotates the tip about +z (limb along +x).
  ASSERT_EQ(s.animations.size(), 1u);
  const Pose& last = s.animations[0].frames.back().pose;
  const auto moved = lbs_positions(rig, last);
  EXPECT_LT((moved[4] - Vec3(1, 1, 0)).norm(), 1e-6);  // (2,0,0) turned 90 degrees about (1,0,0)
  fs::remove_all(dir);
}

TEST(RigImport, ClipKeysAreInterpolatedAtTheFrameRate) {
  const fs::path dir = scratch_folder("clip");
  RigImportOptions options;
  options.frame_rate = 4.0;  // frames at 0, 0.25, ..., 1 s between keys at 0 and 1 s
  const Scene s = import_rig_scene(write_strip(dir / "wave.assbin", {.clip = true}), options);
  const Animation* wave = s.find_animation("wave");
  ASSERT_NE(wave, nullptr);
  ASSERT_EQ(wave->frames.size(), 5u);
  const int tip = s.rig.skeleton.find("tip_bone");
  for (std::size_t f = 0; f < wave->frames.size(); ++f) {
    const double t = 0.25 * static_cast<double>(f);
    EXPECT_NEAR(wave->frames[f].time_s, t, 1e-12);
    // The tip's world transform: translation lerped, rotation slerped about +z.
    const Affine world = s.rig.skeleton.world_pose(wave->frames[f].pose)[tip];
    EXPECT_LT((world.translation() - Vec3(1, 0, 2 * t)).norm(), 1e-6) << f;
    const Eigen::AngleAxisd turn(Eigen::Quaterniond(world.linear()));
    EXPECT_NEAR(turn.angle(), t * M_PI / 2, 1e-6) << f;
    if (f > 0) {
      EXPECT_GT(turn.axis().z(), 0.999) << f;
    }
  }
  fs::remove_all(dir);
}

TEST(RigImport, MeshesAreMergedAndAnUnskinnedOneRidesItsNode) {
  const fs::path dir = scratch_folder("merge");
  const fs::path file = write_strip(dir / "two.assbin", {.clip = true, .static_part = true});
  const Scene s = import_rig_scene(file);
  ASSERT_EQ(s.rig.bind_mesh.vertex_count(), 9u);
  ASSERT_EQ(s.rig.bind_mesh.triangle_count(), 5u);
  const int tip = s.rig.skeleton.find("tip_bone");
  // The badge sits on the tip bone's node: bind positions in world space, weight 1 to it.
  EXPECT_LT((s.rig.bind_mesh.positions[6] - Vec3(1.5, 0, 1)).norm(), 1e-6);
  EXPECT_EQ(s.rig.weights.dominant(6).bone, static_cast<std::uint32_t>(tip));
  EXPECT_DOUBLE_EQ(s.rig.weights.dominant(6).weight, 1.0);
  // ... and moves rigidly with it: at the end of the clip the tip turned 90 degrees about +z
  // and rose by 2.
  const auto moved = lbs_positions(s.rig, s.find_animation("wave")->frames.back().pose);
  EXPECT_LT((moved[6] - Vec3(1, 0.5, 3)).norm(), 1e-5);
  RigImportOptions only_badge;
  only_badge.mesh_name = "tip_bone";  // assbin drops mesh names: the node that carries it
  EXPECT_EQ(import_rig_scene(file, only_badge).rig.bind_mesh.vertex_count(), 3u);
  fs::remove_all(dir);
}

TEST(RigImport, WeightsNotSummingToOneAreNormalisedAndCounted) {
  const fs::path dir = scratch_folder("weights");
  const fs::path file = write_strip(dir / "heavy.assbin", {.weight_scale = 1.5f});
  WarningLog warnings;
  const Scene s = import_rig_scene(file, {}, &warnings);
  EXPECT_EQ(warnings.count("weights_normalised"), 6u);
  for (std::size_t v = 0; v < s.rig.weights.vertex_count(); ++v) {
    double sum = 0;
    for (const Influence& inf : s.rig.weights.of(v)) sum += inf.weight;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  RigImportOptions strict;
  strict.weights = WeightPolicy::kStrict;
  const std::string message = error_of(file, strict);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("sum"), std::string::npos) << message;
  fs::remove_all(dir);
}

TEST(RigImport, BoneWithoutNodeStaysStaticUnderTheMeshNodeWithAWarning) {
  const fs::path dir = scratch_folder("ghost");
  const fs::path file = write_strip(dir / "ghost.assbin", {.ghost_bone = true});
  WarningLog warnings;
  const Scene s = import_and_complete_rig(file, {}, {}, &warnings);
  EXPECT_EQ(warnings.count("bone_without_node"), 1u);
  ASSERT_FALSE(warnings.examples().empty());
  EXPECT_NE(warnings.examples().front().find("'ghost'"), std::string::npos);
  const Rig& rig = s.rig;
  EXPECT_LT(rig.skeleton.find("ghost"), 0);
  const int mesh_node = rig.skeleton.find("strip_node");
  ASSERT_GE(mesh_node, 0);
  // The ghost's vertices (the tip end) follow the mesh's node: whatever the pose of the
  // file's bones, they stay where they are.
  EXPECT_EQ(rig.weights.dominant(5).bone, static_cast<std::uint32_t>(mesh_node));
  ASSERT_FALSE(s.animations.empty());
  for (const Frame& frame : s.animations.front().frames) {
    const auto moved = lbs_positions(rig, frame.pose);
    EXPECT_LT((moved[5] - rig.bind_mesh.positions[5]).norm(), 1e-9);
    for (const Vec3& p : moved) EXPECT_TRUE(p.allFinite());
  }
  fs::remove_all(dir);
}

// A DirectX .x file, written as such tools write it: the mesh's SkinWeights name a frame
// ("Ghost") that the hierarchy does not have.
TEST(RigImport, XFileWithABoneNoFrameCarriesImports) {
  const fs::path dir = scratch_folder("ghost_x");
  const fs::path file = dir / "ghost.x";
  const char* identity = "1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,0.0,1.0;;";
  std::ofstream(file) << "xof 0303txt 0032\n"
                      << "Frame Root {\n FrameTransformMatrix { " << identity << " }\n"
                      << " Frame Bone1 {\n  FrameTransformMatrix { " << identity << " }\n }\n"
                      << " Mesh Tet {\n  4;\n  0.0;0.0;0.0;,\n  1.0;0.0;0.0;,\n  0.0;1.0;0.0;,\n"
                      << "  0.0;0.0;1.0;;\n  4;\n  3;0,2,1;,\n  3;0,1,3;,\n  3;0,3,2;,\n"
                      << "  3;1,2,3;;\n  XSkinMeshHeader { 2; 4; 2; }\n"
                      << "  SkinWeights {\n   \"Bone1\";\n   2;\n   0,1;\n   1.0,1.0;\n   "
                      << identity << "\n  }\n"
                      << "  SkinWeights {\n   \"Ghost\";\n   2;\n   2,3;\n   1.0,1.0;\n   "
                      << identity << "\n  }\n }\n}\n";
  WarningLog warnings;
  const Scene s = import_rig_scene(file, {}, &warnings);
  EXPECT_EQ(warnings.count("bone_without_node"), 1u);
  EXPECT_EQ(s.rig.bind_mesh.vertex_count(), 4u);
  EXPECT_GE(s.rig.skeleton.find("Bone1"), 0);
  EXPECT_LT(s.rig.skeleton.find("Ghost"), 0);
  fs::remove_all(dir);
}

TEST(RigImport, EmptyMeshIsAClearError) {
  const fs::path dir = scratch_folder("empty");
  const fs::path file = write_strip(dir / "empty.assbin", {.empty = true});
  const std::string message = error_of(file);
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("empty"), std::string::npos) << message;
  fs::remove_all(dir);
}

TEST(RigImport, NanKeyInAClipIsAClearError) {
  // Without the check the clip imports and every frame after the key is NaN.
  const fs::path dir = scratch_folder("nankey");
  const fs::path file = write_strip(dir / "nan.assbin", {.clip = true, .nan_key = true});
  const std::string message = error_of(file);
  EXPECT_NE(message.find(file.string() + ": animation 'wave' frame "), std::string::npos)
      << message;
  EXPECT_NE(message.find("bone 'tip_bone' has a non-finite transform"), std::string::npos)
      << message;
  fs::remove_all(dir);
}

TEST(RigImport, NanInABoneOffsetMatrixNamesTheFile) {
  const fs::path dir = scratch_folder("nanoffset");
  const fs::path file = write_strip(dir / "nan.assbin", {.nan_offset = true});
  const std::string message = error_of(file);
  EXPECT_NE(message.find(file.string() + ": "), std::string::npos) << message;
  EXPECT_NE(message.find("'tip_bone'"), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
  fs::remove_all(dir);
}

TEST(RigImport, ZeroLengthBoneGivesFiniteFrames) {
  // Both bones start at the origin: the joint centre is a vertex of the strip, its limb axis
  // comes from the tip's vertices. Every generated frame must stay finite.
  const fs::path dir = scratch_folder("zerobone");
  const Scene s =
      import_and_complete_rig(write_strip(dir / "zero.assbin", {.zero_length_tip = true}));
  ASSERT_EQ(s.rig.joints.size(), 1u);
  EXPECT_TRUE(s.rig.joints[0].limb_axis.allFinite());
  EXPECT_NEAR(s.rig.joints[0].limb_axis.norm(), 1.0, 1e-12);
  ASSERT_FALSE(s.animations.empty());
  for (const Frame& frame : s.animations.front().frames)
    for (const Vec3& p : lbs_positions(s.rig, frame.pose)) ASSERT_TRUE(p.allFinite());
  fs::remove_all(dir);
}

TEST(RigImport, UnreadableAndMissingFilesAreClearErrors) {
  const fs::path dir = scratch_folder("unreadable");
  const fs::path garbage = dir / "garbage.gltf";
  std::ofstream(garbage) << "{ this is not json";
  std::string message = error_of(garbage);
  EXPECT_NE(message.find(garbage.string()), std::string::npos) << message;
  EXPECT_NE(message.find("cannot read"), std::string::npos) << message;
  const fs::path missing = dir / "missing.fbx";
  message = error_of(missing);
  EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
  fs::remove_all(dir);
}

TEST(RigImport, UnknownMeshNameListsTheMeshes) {
  const fs::path dir = scratch_folder("meshname");
  const fs::path file = write_strip(dir / "strip.assbin", {});
  RigImportOptions options;
  options.mesh_name = "body";
  const std::string message = error_of(file, options);
  EXPECT_NE(message.find("'body'"), std::string::npos) << message;
  // Assimp's dump drops mesh names, so the mesh is known by the node that carries it.
  EXPECT_NE(message.find("'strip_node'"), std::string::npos) << message;
  options.mesh_name = "strip_node";
  EXPECT_EQ(import_rig_scene(file, options).rig.bind_mesh.vertex_count(), 6u);
  fs::remove_all(dir);
}

// ---- The two steps on their own -------------------------------------------------------

TEST(RigImport, ImportAloneGivesTheFilesContentAndNoRigging) {
  const fs::path dir = scratch_folder("importonly");
  const Scene s = import_rig_scene(write_strip(dir / "strip.assbin", {}));
  EXPECT_EQ(s.name, "strip");
  EXPECT_EQ(s.rig.bind_mesh.vertex_count(), 6u);
  EXPECT_EQ(s.rig.weights.vertex_count(), 6u);
  EXPECT_GE(s.rig.skeleton.find("tip_bone"), 0);
  // No clip in the file, and nothing a rigging step would add.
  EXPECT_TRUE(s.animations.empty());
  EXPECT_TRUE(s.rig.joints.empty());
  EXPECT_TRUE(s.rig.layout.kind.empty());
  EXPECT_EQ(s.rig.limb_radius, Rig{}.limb_radius);
  fs::remove_all(dir);
}

TEST(RigImport, CompletingAnImportedRigIsTheConvenience) {
  const fs::path dir = scratch_folder("complete");
  const fs::path file = write_strip(dir / "heavy.assbin", {.weight_scale = 1.5f});
  WarningLog both_warnings, step_warnings;
  const Scene both = import_and_complete_rig(file, {}, {}, &both_warnings);
  Scene steps = import_rig_scene(file, {}, &step_warnings);
  complete_rig(steps, {}, file.string(), &step_warnings);
  EXPECT_EQ(step_warnings.counts(), both_warnings.counts());
  EXPECT_EQ(step_warnings.examples(), both_warnings.examples());
  ASSERT_EQ(steps.rig.joints.size(), 1u);
  EXPECT_EQ(steps.rig.joints[0].name, both.rig.joints[0].name);
  EXPECT_EQ(steps.rig.joints[0].bind_radius, both.rig.joints[0].bind_radius);
  EXPECT_EQ(steps.rig.limb_radius, both.rig.limb_radius);
  EXPECT_EQ(steps.rig.layout.kind, both.rig.layout.kind);
  EXPECT_EQ(steps.rig.layout.chains.size(), both.rig.layout.chains.size());
  ASSERT_EQ(steps.animations.size(), 1u);
  EXPECT_EQ(steps.animations[0].name, "bend");
  EXPECT_EQ(steps.animations[0].frames.size(), both.animations[0].frames.size());
  fs::remove_all(dir);
}

TEST(RigCompletion, CompletesARigFromAnySource) {
  CylinderParams p;
  p.rings = 16;
  p.segments = 12;
  const Scene cylinder = make_cylinder_scene(p);
  Scene bare = cylinder;
  bare.rig.joints.clear();
  bare.rig.layout = {};
  bare.animations.clear();
  RiggingOptions options;
  options.sweep.step_deg = 45.0;
  complete_rig(bare, options, "bare cylinder");
  ASSERT_EQ(bare.rig.joints.size(), 1u);
  EXPECT_EQ(bare.rig.joints[0].name, "lower");  // the child bone's name, as imported
  EXPECT_EQ(bare.rig.joints[0].child_bone, cylinder.rig.joints[0].child_bone);
  EXPECT_EQ(bare.rig.layout.kind.size(), bare.rig.bind_mesh.vertex_count());
  EXPECT_GT(bare.rig.limb_radius, 0.0);
  ASSERT_EQ(bare.animations.size(), 1u);
  EXPECT_EQ(bare.animations[0].frames.size(), 3u);  // 0, 45, 90
  // A clip already there is kept, and no sweep is added.
  Scene with_clip = cylinder;
  complete_rig(with_clip, {}, "cylinder");
  EXPECT_EQ(with_clip.animations.size(), cylinder.animations.size());
}

TEST(RigCompletion, RigWithoutJointsGetsTheBindPose) {
  Scene rigid;
  rigid.name = rigid.rig.name = "triangle";
  rigid.rig.bind_mesh.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  rigid.rig.bind_mesh.triangles = {Triangle{0, 1, 2}};
  rigid.rig.skeleton = Skeleton({Bone{"root", -1, Affine::Identity()}});
  rigid.rig.weights = SkinWeights::from_lists({{{0, 1.0}}, {{0, 1.0}}, {{0, 1.0}}}, 1,
                                              WeightPolicy::kStrict, "triangle");
  complete_rig(rigid, {}, "triangle");
  EXPECT_TRUE(rigid.rig.joints.empty());
  ASSERT_EQ(rigid.animations.size(), 1u);
  EXPECT_EQ(rigid.animations[0].name, "bind");
  ASSERT_EQ(rigid.animations[0].frames.size(), 1u);
  // No joint: half the smallest extent is none here (flat), so a share of the diagonal.
  EXPECT_NEAR(rigid.rig.limb_radius, 0.05 * std::sqrt(2.0), 1e-12);
}

TEST(RigCompletion, UnknownSweepJointNamesTheRig) {
  Scene cylinder = make_cylinder_scene({.rings = 8, .segments = 6});
  cylinder.animations.clear();
  RiggingOptions options;
  options.sweep.joints = {"knee"};
  try {
    complete_rig(cylinder, options, "cylinder");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'knee'"), std::string::npos) << e.what();
  }
}

TEST(RigExport, FramesRoundTripThroughEveryFormat) {
  const fs::path dir = scratch_folder("frames");
  CylinderParams p;
  p.rings = 8;
  p.segments = 6;
  const Scene cylinder = make_cylinder_scene(p);
  const auto bent = lbs_positions(cylinder.rig, cylinder.animations.front().frames[9].pose);
  Mesh frame = cylinder.rig.bind_mesh;
  frame.positions = bent;
  for (const std::string ext : {".gltf", ".glb", ".ply", ".obj"}) {
    const fs::path file = dir / ("frame" + ext);
    export_frame(file, frame, Overwrite::kNo);
    EXPECT_THROW(export_frame(file, frame, Overwrite::kNo), InputError)
        << "refuses to overwrite " << ext;
    export_frame(file, frame, Overwrite::kYes);
    const Scene back = import_rig_scene(file);  // a static mesh imports as a one-bone rig
    ASSERT_EQ(back.rig.bind_mesh.vertex_count(), frame.vertex_count()) << ext;
    // Some readers (OBJ) reorder vertices: match each one to its nearest.
    for (const Vec3& want : frame.positions) {
      double nearest = 1e9;
      for (const Vec3& got : back.rig.bind_mesh.positions)
        nearest = std::min(nearest, (got - want).norm());
      ASSERT_LT(nearest, 1e-5) << ext;
    }
  }
  // Nothing but the finished files is left behind (no temporaries, one .bin for the .gltf).
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"frame.bin", "frame.glb", "frame.gltf", "frame.obj",
                                             "frame.ply"}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ccm
