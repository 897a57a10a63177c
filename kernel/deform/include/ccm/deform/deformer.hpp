#pragma once
// The one interface every skinning method implements: bind once (in the constructor, doing
// all bind-pose work there), then deform any number of poses.
#include <ccm/core/rig.hpp>
#include <ccm/core/warnings.hpp>
#include <span>
#include <string_view>

namespace ccm {

class Deformer {
 public:
  virtual ~Deformer() = default;
  virtual std::string_view name() const = 0;
  // Writes one position per bind-mesh vertex into `out` (size must match). Thread-safe for
  // concurrent calls with different `out`; parallel inside with oneTBB; deterministic.
  virtual void deform(const Pose& pose, std::span<Vec3> out) const = 0;
  // Bytes a frame must move per vertex (positions in and out, weights, indices, bind data):
  // the benchmarks divide it by the time to compare with the machine's bandwidth.
  virtual double bytes_per_vertex() const = 0;
  // Warnings counted while binding (degenerate chains, fallbacks, ...).
  const WarningLog& warnings() const { return warnings_; }

 protected:
  WarningLog warnings_;
};

}  // namespace ccm
