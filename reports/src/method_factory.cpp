#include <fmt/format.h>

#include <ccm/deform/ccm.hpp>
#include <ccm/deform/cor.hpp>
#include <ccm/deform/ddm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/deform/psd.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/method_table.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <ccm/rigging/limb_layout_options.hpp>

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
  options.knot_rule = ccm.knot_rule;
  options.knot_min_weight = ccm.knot_min_weight;
  options.lbs_ring_stride = ccm.lbs_ring_stride;
  options.ring_chain_reach = ccm.ring_chain_reach;
  return options;
}

// The layout a CCM method runs on: for a generated scene rebuilt from its spec with the
// scenario's layout keys, the variant overriding one of them (sample vertices free, or knot
// rings through the blend zone); an imported rig keeps its own layout (with the sample
// cluster's vertices free when the variant frees them).
CcmLayout ccm_layout(const MethodInfo& method, const Scene& scene, const Scenario& scenario) {
  const CcmVariantOverrides& variant = method.ccm;
  LimbLayoutOptions options = layout_options(scenario.ccm);
  if (variant.sample_vertices_free) options.sample_cluster = false;
  if (variant.knot_rule) options.knot_rule = *variant.knot_rule;
  for (const SceneSpec& spec : scenario.scenes) {
    if (spec.name != scene.name || spec.kind == SceneKind::kRig) continue;
    Scene rebuilt = build_scene(spec, options);
    if (rebuilt.rig.bind_mesh.vertex_count() == scene.rig.bind_mesh.vertex_count())
      return std::move(rebuilt.rig.layout);
  }
  if (variant.knot_rule)
    throw InputError(fmt::format("scene '{}': method '{}' needs a generated scene (cylinder, arm)",
                                 scene.name, method.name));
  CcmLayout layout = scene.rig.layout;
  if (variant.sample_vertices_free)
    for (ClusterKind& kind : layout.kind)
      if (kind == ClusterKind::kSample) kind = ClusterKind::kFree;
  return layout;
}

// The scenario's [ccm] settings with the variant's overrides.
CcmParams ccm_params(const MethodInfo& method, const CcmSettings& ccm) {
  const CcmVariantOverrides& variant = method.ccm;
  CcmParams params;
  params.alpha = variant.alpha.value_or(ccm.alpha);
  params.tension = ccm.tension;
  params.tangent_rule = ccm.tangent_rule;
  params.bulge_amplitude = variant.fig3_bulge ? ccm.fig3_bulge_amplitude : ccm.bulge_amplitude;
  params.sample_blend = ccm.sample_blend;
  params.spline_frame = variant.spline_frame.value_or(ccm.spline_frame);
  return params;
}

}  // namespace

MethodInstance make_method(const std::string& method, const Scene& scene, const Scenario& scenario,
                           const ReferenceShapeFunction& reference) {
  const MethodInfo* info = find_method(method);
  if (!info)
    throw InputError(
        fmt::format("scene '{}': method '{}' is not available in this build", scene.name, method));
  MethodInstance instance;
  switch (info->kind) {
    case MethodKind::kLbs:
      instance.deformer = std::make_unique<LinearBlendSkinning>(scene.rig);
      break;
    case MethodKind::kDqs:
      instance.deformer = std::make_unique<DualQuaternionSkinning>(scene.rig);
      break;
    case MethodKind::kCor:
      instance.deformer = std::make_unique<CenterOfRotationSkinning>(scene.rig, scenario.cor);
      break;
    case MethodKind::kDdm:
      instance.deformer = std::make_unique<DirectDeltaMush>(scene.rig, scenario.ddm);
      break;
    case MethodKind::kPsd: {
      auto psd = std::make_unique<PoseSpaceDeformation>(
          scene.rig, sample_shapes(scene, scenario.psd.sample_bends_deg, scenario, reference,
                                   method, instance.warnings));
      instance.sample_vertices = psd->sample_vertices();
      instance.deformer = std::move(psd);
      break;
    }
    case MethodKind::kCcm: {
      auto ccm = std::make_unique<ControlClusterMethod>(
          scene.rig, ccm_params(*info, scenario.ccm),
          sample_shapes(scene, {scenario.ccm.sample_bend_deg}, scenario, reference, method,
                        instance.warnings),
          ccm_layout(*info, scene, scenario));
      instance.sample_vertices = ccm->sample_vertices();
      instance.deformer = std::move(ccm);
      break;
    }
  }
  return instance;
}

}  // namespace ccm::reports
