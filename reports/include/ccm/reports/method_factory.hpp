#pragma once
// Builds the deformer a scenario names for a scene, with the sample shapes PSD and CCM need
// taken from the reference shapes. Besides "lbs", "dqs", "psd" and "ccm", the CCM variants:
// "ccm_no_sample" (the sample cluster's vertices free), "ccm_no_free_joint" (knot rings
// through the blend zone), "ccm_world" (the paper's world-space splines) and "ccm_bulge"
// (the Fig. 3 biceps bulge, [ccm] fig3_bulge_amplitude), "ccm_centripetal" and
// "ccm_uniform" (alpha 0.5 and 0: the paper's parameterisation comparison).
#include <ccm/kernel/deformer.hpp>
#include <ccm/kernel/scene.hpp>
#include <ccm/kernel/warnings.hpp>
#include <ccm/reports/scenario.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ccm::reports {

// The reference shape of a pose: the sculpted samples PSD and CCM learn from. Empty when the
// scene has no reference (the sample then comes from DQS, with a counted warning).
using ReferenceShapeFunction = std::function<std::vector<Vec3>(const Pose&)>;

struct MethodInstance {
  std::unique_ptr<Deformer> deformer;
  // Vertices a user must sculpt: PSD every vertex a sample displaces, CCM its sample
  // clusters; empty for LBS and DQS, which need no sculpting.
  std::optional<std::size_t> sample_vertices;
  WarningLog warnings;  // binding findings of the factory (a sample taken from DQS instead)
};

// Throws InputError naming the method and scene when the method is unknown or cannot bind
// (for example PSD without a reference shape).
MethodInstance make_method(const std::string& method, const Scene& scene, const Scenario& scenario,
                           const ReferenceShapeFunction& reference);

}  // namespace ccm::reports
