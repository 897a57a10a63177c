#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/deformer.hpp>
#include <vector>

namespace ccm {

Deformer::Deformer(const Rig& rig) : rig_(rig) {
  validate_rig(rig);
}

void Deformer::deform(const Pose& pose, std::span<Vec3> out) const {
  const std::size_t n = rig_.bind_mesh.vertex_count();
  if (out.size() != n)
    throw InputError(
        fmt::format("{}: output has {} positions, mesh has {}", name(), out.size(), n));
  const std::vector<Mat34> skinning = rig_.skeleton.skinning_matrices(pose);
  deform_frame(FrameInputs{pose, skinning}, out);
}

double Deformer::skinning_bytes_per_vertex() const {
  const double n = static_cast<double>(rig_.bind_mesh.vertex_count());
  const double influences = static_cast<double>(rig_.weights.influences().size());
  return 2.0 * sizeof(Vec3) + sizeof(std::uint32_t) + influences / n * sizeof(Influence);
}

}  // namespace ccm
