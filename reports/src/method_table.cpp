#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <ccm/reports/method_table.hpp>

namespace ccm::reports {
namespace {

// One override each: what a CCM variant changes (spelled as functions rather than designated
// initializers, which would warn about every member left out).
constexpr CcmVariantOverrides alpha_of(double alpha) {
  CcmVariantOverrides overrides;
  overrides.alpha = alpha;
  return overrides;
}
constexpr CcmVariantOverrides fig3_bulge() {
  CcmVariantOverrides overrides;
  overrides.fig3_bulge = true;
  return overrides;
}
constexpr CcmVariantOverrides spline_frame_of(SplineFrame frame) {
  CcmVariantOverrides overrides;
  overrides.spline_frame = frame;
  return overrides;
}
constexpr CcmVariantOverrides sample_vertices_free() {
  CcmVariantOverrides overrides;
  overrides.sample_vertices_free = true;
  return overrides;
}
constexpr CcmVariantOverrides knot_rule_of(KnotRule rule) {
  CcmVariantOverrides overrides;
  overrides.knot_rule = rule;
  return overrides;
}

// The ccm_* rows are CCM's ablations and variants; their overrides say what each changes.
constexpr std::array kMethods{
    MethodInfo{"lbs", MethodKind::kLbs, "linear blend skinning", {}},
    MethodInfo{"dqs", MethodKind::kDqs, "dual quaternion skinning", {}},
    MethodInfo{"psd", MethodKind::kPsd, "pose space deformation from the [psd] sample bends", {}},
    MethodInfo{"ccm", MethodKind::kCcm, "the Control Cluster Method as [ccm] sets it", {}},
    MethodInfo{"ccm_no_sample", MethodKind::kCcm, "ablation: the sample cluster's vertices free",
               sample_vertices_free()},
    MethodInfo{"ccm_no_free_joint", MethodKind::kCcm,
               "ablation: knot rings through the blend zone (generated scenes only)",
               knot_rule_of(KnotRule::kBlendRings)},
    MethodInfo{"ccm_world", MethodKind::kCcm, "the paper's world-space splines",
               spline_frame_of(SplineFrame::kWorld)},
    MethodInfo{"ccm_bulge", MethodKind::kCcm,
               "the Fig. 3 biceps bulge ([ccm] fig3_bulge_amplitude)", fig3_bulge()},
    MethodInfo{"ccm_centripetal", MethodKind::kCcm, "centripetal knot intervals (alpha 0.5)",
               alpha_of(0.5)},
    MethodInfo{"ccm_uniform", MethodKind::kCcm, "uniform knot intervals (alpha 0)", alpha_of(0.0)},
    MethodInfo{"cor",
               MethodKind::kCor,
               "optimized centers of rotation (Le and Hodgins 2016) as [cor] sets it",
               {}},
    MethodInfo{
        "ddm", MethodKind::kDdm, "direct delta mush (Le and Lewis 2019) as [ddm] sets it", {}},
};

}  // namespace

std::span<const MethodInfo> method_table() {
  return kMethods;
}

const MethodInfo* find_method(std::string_view name) {
  for (const MethodInfo& method : kMethods)
    if (method.name == name) return &method;
  return nullptr;
}

const std::vector<std::string>& method_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const MethodInfo& method : kMethods) result.emplace_back(method.name);
    return result;
  }();
  return names;
}

const std::vector<std::string>& base_method_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const MethodInfo& method : kMethods)
      if (method.ccm.changes_nothing()) result.emplace_back(method.name);
    return result;
  }();
  return names;
}

std::string method_name_list() {
  return fmt::format("{}", fmt::join(method_names(), ", "));
}

}  // namespace ccm::reports
