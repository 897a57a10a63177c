#pragma once
// Builds the deformer a scenario names for a scene, with the sample shapes PSD and CCM need
// taken from the reference shapes. The methods, CCM's variants among them, and what each
// variant overrides are the rows of method_table.hpp.
#include <ccm/core/scene.hpp>
#include <ccm/core/warnings.hpp>
#include <ccm/deform/deformer.hpp>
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
