#include <fmt/format.h>

#include <ccm/kernel/dqs.hpp>
#include <ccm/kernel/lbs.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/scene_factory.hpp>

namespace ccm::reports {

MethodInstance make_method(const std::string& method, const Scene& scene, const Scenario& scenario,
                           const ReferenceShapeFunction& reference) {
  (void)scenario;
  (void)reference;
  MethodInstance instance;
  if (method == "lbs") {
    instance.deformer = std::make_unique<LinearBlendSkinning>(scene.rig);
  } else if (method == "dqs") {
    instance.deformer = std::make_unique<DualQuaternionSkinning>(scene.rig);
  } else {
    throw InputError(
        fmt::format("scene '{}': method '{}' is not available in this build", scene.name, method));
  }
  return instance;
}

}  // namespace ccm::reports
