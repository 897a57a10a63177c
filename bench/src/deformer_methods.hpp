#pragma once
// The skinning methods the benchmarks time: how to bind each one to a scene, and how to
// prove once that its output is right before its speed counts.
#include <ccm/core/scene.hpp>
#include <ccm/deform/deformer.hpp>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace ccm::bench {

struct DeformerMethod {
  std::string name;  // "lbs", "dqs", "psd", "ccm": the benchmark family's first component
  // All bind-pose work (the constructor); timed separately as <name>_bind.
  std::function<std::unique_ptr<Deformer>(const Scene&)> bind;
  // Empty when `output` (the deformer's result for `pose` at the current thread count) is
  // right; otherwise what is wrong.
  std::function<std::optional<std::string>(const Scene& scene, const Deformer& deformer,
                                           const Pose& pose, std::span<const Vec3> output)>
      check;
  // Builds the method's inputs that are not bind work (PSD/CCM sample shapes), untimed.
  std::function<void(const Scene&)> prepare = [](const Scene&) {};
};

// Every method the kernel provides in this build (PSD and CCM when their headers exist).
const std::vector<DeformerMethod>& deformer_methods();

}  // namespace ccm::bench
