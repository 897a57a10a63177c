// import_rig_scene's clips: each channel's keys sampled at the frame rate and turned into the
// suite's pose transforms.
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <cmath>

#include "assimp_conversion.hpp"
#include "rig_import_steps.hpp"

namespace ccm::detail {
namespace {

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
    return to_ai_quaternion(to_quat(a).normalized().slerp(f, to_quat(b).normalized()));
  };
  const Vec3 t = to_vec3(sample_keys(ch.mPositionKeys, ch.mNumPositionKeys, ticks,
                                     to_ai_vector(rest.translation()), lerp_vec));
  const Quat r = to_quat(sample_keys(ch.mRotationKeys, ch.mNumRotationKeys, ticks,
                                     to_ai_quaternion(Quat(rest_rotation)), slerp))
                     .normalized();
  const Vec3 s = to_vec3(sample_keys(ch.mScalingKeys, ch.mNumScalingKeys, ticks,
                                     to_ai_vector(rest_scaling.diagonal()), lerp_vec));
  Affine a = Affine::Identity();
  a.translate(t);
  a.rotate(r);
  a.scale(s);
  return a;
}

// The frame times of a clip lasting `duration_s`: every period from 0, and the end.
std::vector<double> frame_times(double duration_s, double frame_rate) {
  // Key times pass through float in most formats: a frame within 1e-4 of a period of the
  // clip's end is its end, not a reason for one more frame.
  const double slack = 1e-4 / frame_rate;
  std::vector<double> times;
  for (int k = 0;; ++k) {
    const double t = k / frame_rate;
    if (t > duration_s + slack) break;
    times.push_back(t);
  }
  if (times.back() < duration_s - slack) times.push_back(duration_s);
  return times;
}

// Each table node's channel in the clip (null for nodes it does not animate).
std::vector<const aiNodeAnim*> channels_by_node(const aiScene& scene, const aiAnimation& clip,
                                                const NodeTable& table) {
  std::vector<const aiNodeAnim*> channel(table.size(), nullptr);
  for (unsigned c = 0; c < clip.mNumChannels; ++c) {
    const aiNodeAnim* ch = clip.mChannels[c];
    const aiNode* node = scene.mRootNode->FindNode(ch->mNodeName);
    if (!node) continue;
    const auto it = table.index.find(node);
    if (it != table.index.end()) channel[it->second] = ch;
  }
  return channel;
}

}  // namespace

std::vector<Animation> convert_animations(const aiScene& scene, const NodeTable& table,
                                          const RigBind& bind, const RigImportOptions& options,
                                          const std::string& source) {
  const std::size_t bone_count = table.size();
  // R_i = L_i^-1 T_i turns the file's local node transform T_i into the suite's pose
  // rotation (W_i = W_p L_i R_i).
  std::vector<Affine> inverse_local(bone_count);
  for (std::size_t i = 0; i < bone_count; ++i)
    inverse_local[i] = (table.parent[i] < 0 ? bind.world[i]
                                            : bind.world[table.parent[i]].inverse() * bind.world[i])
                           .inverse();
  std::vector<Animation> animations;
  const auto taken = [&](const std::string& name) {
    return std::any_of(animations.begin(), animations.end(),
                       [&](const Animation& a) { return a.name == name; });
  };
  for (unsigned a = 0; a < scene.mNumAnimations; ++a) {
    const aiAnimation* clip = scene.mAnimations[a];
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
    const std::vector<const aiNodeAnim*> channel = channels_by_node(scene, *clip, table);
    Animation anim;
    anim.name = clip->mName.length > 0 ? clip->mName.C_Str() : fmt::format("clip_{}", a);
    if (taken(anim.name)) anim.name = fmt::format("{}_{}", anim.name, a);
    for (const double t : frame_times(duration_s, options.frame_rate)) {
      Frame frame;
      frame.time_s = t;
      frame.pose = Pose::identity(bone_count);
      for (std::size_t i = 0; i < bone_count; ++i) {
        const Affine rest = to_affine(table.nodes[i]->mTransformation);
        const Affine local =
            channel[i] ? sample_channel(*channel[i], t * ticks_per_second, rest) : rest;
        frame.pose.local[i] = scaled(inverse_local[i] * local, options.scale);
        // A NaN key would otherwise surface only when a deformer meets this frame.
        if (!frame.pose.local[i].matrix().allFinite())
          throw InputError(fmt::format(
              "{}: animation '{}' frame {} ({:g} s): bone '{}' has a non-finite transform (a NaN "
              "or infinite key)",
              source, anim.name, anim.frames.size(), t, bind.bones[i].name));
      }
      anim.frames.push_back(std::move(frame));
    }
    animations.push_back(std::move(anim));
  }
  return animations;
}

}  // namespace ccm::detail
