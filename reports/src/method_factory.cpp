#include <fmt/format.h>

#include <ccm/kernel/ccm.hpp>
#include <ccm/kernel/dqs.hpp>
#include <ccm/kernel/lbs.hpp>
#include <ccm/kernel/limb_layout_options.hpp>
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

// The generated limbs' layout as the scenario's [ccm] keys say.
LimbLayoutOptions layout_options(const CcmSettings& ccm) {
  LimbLayoutOptions options;
  options.knot_rule = *knot_rule_from_string(ccm.knot_rule);
  options.knot_min_weight = ccm.knot_min_weight;
  options.lbs_ring_stride = ccm.lbs_ring_stride;
  options.ring_chain_reach = ccm.ring_chain_reach;
  return options;
}

// The layout a CCM method runs on: for a generated scene rebuilt from its spec with the
// scenario's layout keys, the ablation overriding one of them ("ccm_no_sample": the sample
// vertices free; "ccm_no_free_joint": knot rings through the blend zone); an imported rig
// keeps its own layout (without the sample cluster for "ccm_no_sample").
CcmLayout ccm_layout(const std::string& method, const Scene& scene, const Scenario& scenario) {
  LimbLayoutOptions options = layout_options(scenario.ccm);
  if (method == "ccm_no_sample") options.sample_cluster = false;
  if (method == "ccm_no_free_joint") options.knot_rule = KnotRule::kBlendRings;
  for (const SceneSpec& spec : scenario.scenes) {
    if (spec.name != scene.name || spec.kind == SceneKind::kRig) continue;
    Scene rebuilt = build_scene(spec, options);
    if (rebuilt.rig.bind_mesh.vertex_count() == scene.rig.bind_mesh.vertex_count())
      return std::move(rebuilt.rig.layout);
  }
  if (method == "ccm_no_free_joint")
    throw InputError(fmt::format("scene '{}': method '{}' needs a generated scene (cylinder, arm)",
                                 scene.name, method));
  CcmLayout layout = scene.rig.layout;
  if (method == "ccm_no_sample")
    for (ClusterKind& kind : layout.kind)
      if (kind == ClusterKind::kSample) kind = ClusterKind::kFree;
  return layout;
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
  } else if (method == "ccm" || method.rfind("ccm_", 0) == 0) {
    CcmParams params;
    // The paper's parameterisation comparison: the scenario's CCM with centripetal or
    // uniform knot intervals in place of its alpha.
    params.alpha = method == "ccm_centripetal" ? 0.5
                   : method == "ccm_uniform"   ? 0.0
                                               : scenario.ccm.alpha;
    params.tension = scenario.ccm.tension;
    params.tangent_rule = *tangent_rule_from_string(scenario.ccm.tangent_rule);
    params.bulge_amplitude =
        method == "ccm_bulge" ? scenario.ccm.fig3_bulge_amplitude : scenario.ccm.bulge_amplitude;
    params.sample_blend = *sample_blend_from_string(scenario.ccm.sample_blend);
    params.spline_frame = method == "ccm_world"
                              ? SplineFrame::kWorld
                              : *spline_frame_from_string(scenario.ccm.spline_frame);
    auto ccm = std::make_unique<ControlClusterMethod>(
        scene.rig, params,
        sample_shapes(scene, {scenario.ccm.sample_bend_deg}, scenario, reference, method,
                      instance.warnings),
        ccm_layout(method, scene, scenario));
    instance.sample_vertices = ccm->sample_vertices();
    instance.deformer = std::move(ccm);
  } else {
    throw InputError(
        fmt::format("scene '{}': method '{}' is not available in this build", scene.name, method));
  }
  return instance;
}

}  // namespace ccm::reports
