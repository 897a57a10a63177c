#pragma once
// The one interface every skinning method implements: bind once (in the constructor, doing
// all bind-pose work there), then deform any number of poses. In the spirit of
// ozz-animation's SkinningJob, the checks and the per-frame preparation every method needs
// live here, once: deform() validates the output and forms the skinning matrices, then hands
// a plain frame to the method's own step, whose hot loop checks nothing.
#include <ccm/core/rig.hpp>
#include <ccm/core/warnings.hpp>
#include <cstddef>
#include <span>
#include <string_view>

namespace ccm {

class Deformer {
 public:
  virtual ~Deformer() = default;
  virtual std::string_view name() const = 0;
  // Writes one position per bind-mesh vertex into `out`. Throws InputError naming the method
  // when `out` has another size, SkeletonError when the pose does not fit the skeleton.
  // Thread-safe for concurrent calls with different `out`; parallel inside with oneTBB;
  // deterministic whatever the thread count.
  void deform(const Pose& pose, std::span<Vec3> out) const;
  // Bytes a frame must move per vertex (positions in and out, weights, indices, bind data):
  // the benchmarks divide it by the time to compare with the machine's bandwidth.
  virtual double bytes_per_vertex() const = 0;
  // Warnings counted while binding (degenerate chains, fallbacks, ...).
  const WarningLog& warnings() const { return warnings_; }
  // The rig bound (kept by reference: it must outlive the deformer).
  const Rig& rig() const { return rig_; }

 protected:
  // Validates `rig` (validate_rig) before any method indexes it.
  explicit Deformer(const Rig& rig);

  // What deform() hands a method's step: the pose, and one skinning matrix S_i per bone.
  struct FrameInputs {
    const Pose& pose;
    std::span<const Mat34> skinning;
  };
  // The method's own pass: `out` has one position per bind-mesh vertex.
  virtual void deform_frame(const FrameInputs& frame, std::span<Vec3> out) const = 0;

  // The bytes of a plain skinning pass per vertex: bind position in, position out, the
  // vertex's offset into the influence rows and its share of the rows. Methods add what they
  // carry beyond it.
  double skinning_bytes_per_vertex() const;

  // Vertices per parallel task of a per-vertex pass: large enough that scheduling is noise,
  // small enough that two cores share a 10k-vertex mesh.
  static constexpr std::size_t kVertexGrain = 2048;

  const Rig& rig_;
  WarningLog warnings_;
};

}  // namespace ccm
