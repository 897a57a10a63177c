// Every deformer's output pinned to the bit: a 64-bit hash of the positions each method gives
// on the default cylinder and arm (and a bench-shaped cylinder) at several poses, recorded
// from the code before the speed work of issue 16. A faster evaluation must give the same
// numbers, not merely close ones, because the default report's metrics are compared value by
// value between versions. The hashes depend on the compiler's floating-point code (GCC on
// x86-64, no -march, no FMA contraction); a port to another toolchain re-records them.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <bit>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/deform/psd.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rig_fixtures.hpp"

namespace ccm {
namespace {

using testing::bend;
using testing::run;

// FNV-1a over the bit patterns of every coordinate: any change in any bit changes it.
std::uint64_t positions_hash(const std::vector<Vec3>& positions) {
  std::uint64_t h = 1469598103934665603ull;
  for (const Vec3& p : positions)
    for (int k = 0; k < 3; ++k) {
      const auto bits = std::bit_cast<std::uint64_t>(p[k]);
      for (int byte = 0; byte < 8; ++byte) {
        h ^= (bits >> (8 * byte)) & 0xffu;
        h *= 1099511628211ull;
      }
    }
  return h;
}

std::vector<ShapeSample> dqs_samples(const Rig& rig, const std::vector<double>& angles) {
  const DualQuaternionSkinning dqs(rig);
  std::vector<ShapeSample> samples;
  for (const double a : angles) samples.push_back({bend(rig, a), run(dqs, rig, bend(rig, a))});
  return samples;
}

// The arm's poses: elbow bends, a wrist twist about the forearm (+x) and both together.
Pose arm_pose(const Rig& rig, double bend_deg, double twist_deg) {
  Pose p = Pose::identity(rig.skeleton.bone_count());
  p.local[1] = Affine(Eigen::AngleAxisd(bend_deg * M_PI / 180.0, Vec3::UnitZ()));
  p.local[2] = Affine(Eigen::AngleAxisd(twist_deg * M_PI / 180.0, Vec3::UnitX()));
  return p;
}

struct Case {
  std::string name;
  std::function<std::unique_ptr<Deformer>(const Rig&)> make;
};

std::vector<Case> cases() {
  const auto ccm = [](CcmParams params, std::vector<double> sample_angles) {
    return [params, sample_angles](const Rig& rig) -> std::unique_ptr<Deformer> {
      return std::make_unique<ControlClusterMethod>(rig, params, dqs_samples(rig, sample_angles));
    };
  };
  CcmParams world;
  world.spline_frame = SplineFrame::kWorld;
  CcmParams rbf;
  rbf.sample_blend = SampleBlend::kPoseSpaceRbf;
  CcmParams paper;
  paper.tangent_rule = TangentRule::kPaper;
  paper.alpha = 0.5;
  CcmParams world_rbf = world;
  world_rbf.sample_blend = SampleBlend::kPoseSpaceRbf;
  // The default report's and the bench's CCM: no bulge (a push of exactly zero every frame).
  CcmParams no_bulge;
  no_bulge.bulge_amplitude = 0.0;
  return {
      {"lbs", [](const Rig& r) { return std::make_unique<LinearBlendSkinning>(r); }},
      {"dqs", [](const Rig& r) { return std::make_unique<DualQuaternionSkinning>(r); }},
      {"psd",
       [](const Rig& r) {
         return std::make_unique<PoseSpaceDeformation>(r, dqs_samples(r, {45, 90, 135}));
       }},
      {"ccm", ccm({}, {90})},
      {"ccm_world", ccm(world, {90})},
      {"ccm_rbf_two_samples", ccm(rbf, {60, 120})},
      {"ccm_paper_centripetal", ccm(paper, {90})},
      {"ccm_world_rbf", ccm(world_rbf, {90})},
      {"ccm_no_samples", ccm({}, {})},
      {"ccm_no_bulge", ccm(no_bulge, {90})},
  };
}

// One line per (scene, case, pose): the hash of the output computed from the code of
// main@e4e08e3, before issue 16.
struct Pinned {
  const char* scene;
  const char* method;
  int pose;
  std::uint64_t hash;
};

// clang-format off
const Pinned kPinned[] = {
#include "deformer_outputs_pinned.inc"
};
// clang-format on

struct PinnedScene {
  std::string name;
  Scene scene;
  std::vector<Pose> poses;
};

std::vector<PinnedScene> scenes() {
  std::vector<PinnedScene> out;
  {
    Scene s = make_cylinder_scene();
    const Rig& r = s.rig;
    std::vector<Pose> poses = {Pose::identity(r.skeleton.bone_count()), bend(r, 30), bend(r, 90),
                               bend(r, 150)};
    out.push_back({"cylinder", std::move(s), std::move(poses)});
  }
  {
    // The benchmark's shape at a test's size (rings = segments).
    CylinderParams p;
    p.rings = 100;
    p.segments = 100;
    Scene s = make_cylinder_scene(p);
    std::vector<Pose> poses = {bend(s.rig, 90), bend(s.rig, 45)};
    out.push_back({"cylinder_100x100", std::move(s), std::move(poses)});
  }
  {
    // The "no free joint" ablation: knot rings inside the blend zone, so chains have many
    // segments there and the ring chains cross them.
    CylinderParams p;
    p.layout.knot_rule = KnotRule::kBlendRings;
    Scene s = make_cylinder_scene(p);
    std::vector<Pose> poses = {bend(s.rig, 60), bend(s.rig, 120)};
    out.push_back({"cylinder_blend_rings", std::move(s), std::move(poses)});
  }
  {
    Scene s = make_arm_scene();
    const Rig& r = s.rig;
    std::vector<Pose> poses = {Pose::identity(r.skeleton.bone_count()), arm_pose(r, 90, 0),
                               arm_pose(r, 0, 120), arm_pose(r, 130, 90)};
    out.push_back({"arm", std::move(s), std::move(poses)});
  }
  return out;
}

std::uint64_t pinned(const std::string& scene, const std::string& method, int pose) {
  for (const Pinned& p : kPinned)
    if (scene == p.scene && method == p.method && pose == p.pose) return p.hash;
  return 0;
}

TEST(DeformerOutputsPinned, EveryMethodGivesTheRecordedBitsOnOneAndTwoThreads) {
  for (const PinnedScene& s : scenes())
    for (const Case& c : cases()) {
      const auto deformer = c.make(s.scene.rig);
      for (std::size_t i = 0; i < s.poses.size(); ++i) {
        const int pose = static_cast<int>(i);
        std::uint64_t serial = 0;
        {
          const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
          serial = positions_hash(run(*deformer, s.scene.rig, s.poses[i]));
        }
        const std::uint64_t parallel = positions_hash(run(*deformer, s.scene.rig, s.poses[i]));
        EXPECT_EQ(serial, parallel) << s.name << " " << c.name << " pose " << pose;
        EXPECT_EQ(parallel, pinned(s.name, c.name, pose))
            << "{\"" << s.name << "\", \"" << c.name << "\", " << pose << ", 0x" << std::hex
            << parallel << "ull},";
      }
    }
}

}  // namespace
}  // namespace ccm
