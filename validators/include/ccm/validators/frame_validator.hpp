#pragma once
// Measures deformed frames of one rig with CGAL (Polygon Mesh Processing). Everything that
// depends only on the bind pose (topology checks, hole caps, bind volume, bind joint
// distances, rest edge lengths, joint regions) is done once in the constructor; measure()
// then costs one pass of each metric. CGAL stays behind this header.
#include <ccm/core/rig.hpp>
#include <ccm/validators/frame_metrics.hpp>
#include <memory>
#include <span>

namespace ccm::validators {

// How the symmetric Hausdorff distance to the reference is found. Both return a distance some
// point attains, at most the error bound below the true one, so they agree to within it.
enum class HausdorffMethod {
  kSharedFaces,  // uses that a frame and its reference share their faces (docs/validators.md)
  kCgal,         // PMP::bounded_error_symmetric_Hausdorff_distance, knowing nothing shared
};

struct ValidatorOptions {
  // Error bound of the bounded-error Hausdorff distance, in units of Rig::limb_radius.
  double hausdorff_error_bound = 1e-3;
  HausdorffMethod hausdorff_method = HausdorffMethod::kSharedFaces;
  // Skip the symmetric Hausdorff distance (the most expensive metric) when false.
  bool compute_hausdorff = true;
  // Close an open bind mesh's holes once (PMP hole filling, no new vertices) so its volume
  // is defined; the metrics then say volume_capped. When false, an open mesh's volume is null.
  bool cap_open_meshes = true;
};

class FrameValidator {
 public:
  // Keeps a reference to `rig`, which must outlive the validator. Never throws on a bad
  // mesh: open meshes are capped (volume_capped), non-manifold ones get null metrics with a
  // reason (see bind_warnings()). Throws InputError (MeshError) only for input no metric can
  // survive: a triangle index out of range, a non-finite bind position, a joint naming a
  // bone the skeleton lacks, a non-positive limb radius.
  explicit FrameValidator(const Rig& rig, ValidatorOptions options = {});
  ~FrameValidator();
  FrameValidator(FrameValidator&&) noexcept;
  FrameValidator& operator=(FrameValidator&&) noexcept;

  // `positions`: the deformed frame, one per bind-mesh vertex. `pose`: the pose it was
  // deformed with (places the joint centres). `reference`: the reference shape of the same
  // pose, or empty (reference metrics are then null with a reason). Throws LogicError when a
  // size does not match the rig. Thread-safe, deterministic.
  FrameMetrics measure(const Pose& pose, std::span<const Vec3> positions,
                       std::span<const Vec3> reference = {}) const;

  // The enclosed bind volume the ratios divide by (empty when undefined), and why not.
  const Metric& bind_volume() const;
  // Triangles added to close the bind mesh's holes (empty for a closed mesh).
  const std::vector<Triangle>& cap_triangles() const;
  // Bind-time findings (open mesh capped, non-manifold, inward orientation, ...).
  const WarningLog& bind_warnings() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace ccm::validators
