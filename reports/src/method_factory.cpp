#include <fmt/format.h>

#include <ccm/kernel/ccm.hpp>
#include <ccm/kernel/dqs.hpp>
#include <ccm/kernel/lbs.hpp>
#include <ccm/kernel/psd.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/scene_factory.hpp>

namespace ccm::reports {
namespace {

// Sample shapes are the reference shapes at the scene's bend poses: the suite stands in for
// the artist who would sculpt them.
std::vector<ShapeSample> reference_samples(const Scene& scene, const std::vector<double>& angles,
                                           const ReferenceShapeFunction& reference,
                                           const std::string& method) {
  if (!reference)
    throw InputError(fmt::format("scene '{}': method '{}' needs reference shapes (validators)",
                                 scene.name, method));
  std::vector<ShapeSample> samples;
  for (double angle : angles) {
    ShapeSample sample;
    sample.pose = bend_pose(scene, angle);
    sample.positions = reference(sample.pose);
    samples.push_back(std::move(sample));
  }
  return samples;
}

}  // namespace

MethodInstance make_method(const std::string& method, const Scene& scene, const Scenario& scenario,
                           const ReferenceShapeFunction& reference) {
  (void)scenario;  // unused when PSD and CCM are not built
  (void)reference;
  MethodInstance instance;
  if (method == "lbs") {
    instance.deformer = std::make_unique<LinearBlendSkinning>(scene.rig);
  } else if (method == "dqs") {
    instance.deformer = std::make_unique<DualQuaternionSkinning>(scene.rig);
  } else if (method == "psd") {
    auto psd = std::make_unique<PoseSpaceDeformation>(
        scene.rig, reference_samples(scene, scenario.psd.sample_bends_deg, reference, method));
    instance.sample_vertices = psd->sample_vertices();
    instance.deformer = std::move(psd);
  } else if (method == "ccm") {
    CcmParams params;
    params.alpha = scenario.ccm.alpha;
    params.tension = scenario.ccm.tension;
    params.tangent_rule = *tangent_rule_from_string(scenario.ccm.tangent_rule);
    params.bulge_amplitude = scenario.ccm.bulge_amplitude;
    auto ccm = std::make_unique<ControlClusterMethod>(
        scene.rig, params,
        reference_samples(scene, {scenario.ccm.sample_bend_deg}, reference, method));
    instance.sample_vertices = ccm->sample_vertices();
    instance.deformer = std::move(ccm);
  } else {
    throw InputError(
        fmt::format("scene '{}': method '{}' is not available in this build", scene.name, method));
  }
  return instance;
}

}  // namespace ccm::reports
