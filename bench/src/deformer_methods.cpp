#include "deformer_methods.hpp"

#include <fmt/format.h>
#include <tbb/global_control.h>

#include <ccm/deform/cor.hpp>
#include <ccm/deform/ddm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <map>
#include <utility>

#include "bench_scenes.hpp"
#include "output_check.hpp"
#include "plain_skinning.hpp"

// PSD and CCM join as soon as the kernel provides them (they were written in parallel).
#if __has_include(<ccm/deform/psd.hpp>)
#include <ccm/deform/psd.hpp>
#define CCM_BENCH_HAVE_PSD 1
#endif
#if __has_include(<ccm/deform/ccm.hpp>)
#include <ccm/deform/ccm.hpp>
#define CCM_BENCH_HAVE_CCM 1
#endif

namespace ccm::bench {
namespace {

// Fast kernels and the plain loops differ only by rounding (different summation order).
constexpr double kSameResultTolerance = 1e-9;

std::optional<std::string> check_against(const std::string& what, std::span<const Vec3> output,
                                         const std::vector<Vec3>& expected) {
  return compare_positions(what, output, expected, kSameResultTolerance);
}

// For methods with no independent plain implementation here (PSD, CCM, CoR, DDM): the result must
// be the same whatever the thread count (the single-threaded run is the plain one), the bind pose
// must be reproduced, and a bent pose must stay within a limb radius of plain LBS (the corrections
// are local; a kernel that skips vertices or writes garbage lands far away).
std::optional<std::string> check_by_properties(const Scene& scene, const Deformer& deformer,
                                               const Pose& pose, std::span<const Vec3> output) {
  const Rig& rig = scene.rig;
  const std::string name(deformer.name());
  std::vector<Vec3> single_threaded(output.size());
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    deformer.deform(pose, single_threaded);
  }
  if (auto e =
          compare_positions(name + " vs its single-threaded run", output, single_threaded, 0.0))
    return e;
  std::vector<Vec3> rest(output.size());
  deformer.deform(Pose::identity(rig.skeleton.bone_count()), rest);
  if (auto e = compare_positions(name + " in the bind pose", rest, rig.bind_mesh.positions,
                                 kSameResultTolerance * 1e3))
    return e;
  return compare_positions(name + " vs plain LBS", output, plain_linear_blend_skinning(rig, pose),
                           rig.limb_radius);
}

#if defined(CCM_BENCH_HAVE_PSD) || defined(CCM_BENCH_HAVE_CCM)
// Stand-in sculpted shapes: DQS at the given bends. Their quality does not matter for speed;
// what matters is that they displace the blend zone as a sculpt would, so PSD and CCM do
// their full per-frame work. Built once per scene, outside the timed bind.
const std::vector<ShapeSample>& dqs_samples(const Scene& scene,
                                            const std::vector<double>& angles_deg) {
  static std::map<std::pair<const Scene*, std::vector<double>>, std::vector<ShapeSample>> cache;
  auto key = std::make_pair(&scene, angles_deg);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  std::vector<ShapeSample> samples;
  for (const double angle : angles_deg) {
    const Pose pose = bend_pose(scene, angle);
    samples.push_back({pose, plain_dual_quaternion_skinning(scene.rig, pose)});
  }
  return cache[key] = std::move(samples);
}
const std::vector<double> kPsdSampleBends = {45.0, 90.0, 135.0};
const std::vector<double> kCcmSampleBends = {90.0};  // the paper's elbow: one sample
#endif

std::vector<DeformerMethod> make_methods() {
  std::vector<DeformerMethod> methods;
  methods.push_back(
      {"lbs", [](const Scene& s) { return std::make_unique<LinearBlendSkinning>(s.rig); },
       [](const Scene& s, const Deformer&, const Pose& pose, std::span<const Vec3> out) {
         return check_against("lbs vs plain LBS", out, plain_linear_blend_skinning(s.rig, pose));
       }});
  methods.push_back(
      {"dqs", [](const Scene& s) { return std::make_unique<DualQuaternionSkinning>(s.rig); },
       [](const Scene& s, const Deformer&, const Pose& pose, std::span<const Vec3> out) {
         return check_against("dqs vs plain DQS", out, plain_dual_quaternion_skinning(s.rig, pose));
       }});
  // CoR and DDM at the defaults of the report's [cor] and [ddm] (the kernel's), checked by
  // their properties: no plain second implementation here (tests/kernel pins their math).
  methods.push_back(
      {"cor", [](const Scene& s) { return std::make_unique<CenterOfRotationSkinning>(s.rig); },
       [](const Scene& s, const Deformer& d, const Pose& pose, std::span<const Vec3> out) {
         return check_by_properties(s, d, pose, out);
       }});
  methods.push_back(
      {"ddm", [](const Scene& s) { return std::make_unique<DirectDeltaMush>(s.rig); },
       [](const Scene& s, const Deformer& d, const Pose& pose, std::span<const Vec3> out) {
         return check_by_properties(s, d, pose, out);
       }});
#ifdef CCM_BENCH_HAVE_PSD
  methods.push_back({"psd",
                     [](const Scene& s) {
                       return std::make_unique<PoseSpaceDeformation>(
                           s.rig, dqs_samples(s, kPsdSampleBends));
                     },
                     [](const Scene& s, const Deformer& d, const Pose& pose,
                        std::span<const Vec3> out) { return check_by_properties(s, d, pose, out); },
                     [](const Scene& s) { dqs_samples(s, kPsdSampleBends); }});
#endif
#ifdef CCM_BENCH_HAVE_CCM
  // "ccm" is the CCM the default report runs (scenarios/default.toml: no bulge, the paper's
  // Fig. 2); "ccm_bulge" adds the Fig. 3 biceps bulge at the kernel's default amplitude.
  for (const bool bulge : {false, true}) {
    CcmParams params;
    if (!bulge) params.bulge_amplitude = 0.0;
    methods.push_back(
        {bulge ? "ccm_bulge" : "ccm",
         [params](const Scene& s) {
           return std::make_unique<ControlClusterMethod>(s.rig, params,
                                                         dqs_samples(s, kCcmSampleBends));
         },
         [](const Scene& s, const Deformer& d, const Pose& pose, std::span<const Vec3> out) {
           return check_by_properties(s, d, pose, out);
         },
         [](const Scene& s) { dqs_samples(s, kCcmSampleBends); }});
  }
#endif
  return methods;
}

}  // namespace

const std::vector<DeformerMethod>& deformer_methods() {
  static const std::vector<DeformerMethod> methods = make_methods();
  return methods;
}

}  // namespace ccm::bench
