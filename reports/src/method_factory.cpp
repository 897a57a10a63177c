#include <fmt/format.h>

#include <ccm/kernel/ccm.hpp>
#include <ccm/kernel/dqs.hpp>
#include <ccm/kernel/lbs.hpp>
#include <ccm/kernel/psd.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/scene_factory.hpp>

namespace ccm::reports {
namespace {

// The suite stands in for the artist who would sculpt the sample shapes (scenario key
// [samples] source): the DQS pose, or the reference shape at the scene's bend poses.
std::vector<ShapeSample> sample_shapes(const Scene& scene, const std::vector<double>& angles,
                                       const Scenario& scenario,
                                       const ReferenceShapeFunction& reference,
                                       const std::string& method, WarningLog& warnings) {
  const bool from_reference = scenario.samples.source == "reference";
  if (from_reference && !reference)
    throw InputError(fmt::format("scene '{}': method '{}' needs reference shapes (validators)",
                                 scene.name, method));
  const DualQuaternionSkinning dqs(scene.rig);
  std::vector<ShapeSample> samples;
  for (double angle : angles) {
    ShapeSample sample;
    sample.pose = bend_pose(scene, angle);
    if (from_reference) sample.positions = reference(sample.pose);
    if (from_reference && sample.positions.empty())
      warnings.add("sample_from_dqs",
                   fmt::format("scene '{}': {}: no reference shape at {} degrees; the sample is "
                               "the DQS pose",
                               scene.name, method, angle));
    if (sample.positions.empty()) {
      sample.positions.resize(scene.rig.bind_mesh.vertex_count());
      dqs.deform(sample.pose, sample.positions);
    }
    samples.push_back(std::move(sample));
  }
  return samples;
}

}  // namespace

MethodInstance make_method(const std::string& method, const Scene& scene, const Scenario& scenario,
                           const ReferenceShapeFunction& reference) {
  MethodInstance instance;
  if (method == "lbs") {
    instance.deformer = std::make_unique<LinearBlendSkinning>(scene.rig);
  } else if (method == "dqs") {
    instance.deformer = std::make_unique<DualQuaternionSkinning>(scene.rig);
  } else if (method == "psd") {
    auto psd = std::make_unique<PoseSpaceDeformation>(
        scene.rig, sample_shapes(scene, scenario.psd.sample_bends_deg, scenario, reference, method,
                                 instance.warnings));
    instance.sample_vertices = psd->sample_vertices();
    instance.deformer = std::move(psd);
  } else if (method == "ccm") {
    CcmParams params;
    params.alpha = scenario.ccm.alpha;
    params.tension = scenario.ccm.tension;
    params.tangent_rule = *tangent_rule_from_string(scenario.ccm.tangent_rule);
    params.bulge_amplitude = scenario.ccm.bulge_amplitude;
    params.sample_blend = *sample_blend_from_string(scenario.ccm.sample_blend);
    auto ccm = std::make_unique<ControlClusterMethod>(
        scene.rig, params,
        sample_shapes(scene, {scenario.ccm.sample_bend_deg}, scenario, reference, method,
                      instance.warnings));
    instance.sample_vertices = ccm->sample_vertices();
    instance.deformer = std::move(ccm);
  } else {
    throw InputError(
        fmt::format("scene '{}': method '{}' is not available in this build", scene.name, method));
  }
  return instance;
}

}  // namespace ccm::reports
