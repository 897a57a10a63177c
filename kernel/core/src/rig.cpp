#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/core/rig.hpp>
#include <cmath>

namespace ccm {

void validate_rig(const Rig& rig) {
  const std::size_t n = rig.bind_mesh.vertex_count();
  validate_mesh(rig.bind_mesh, rig.name);
  if (rig.weights.vertex_count() != n)
    throw InputError(
        fmt::format("{}: {} weight rows for {} vertices", rig.name, rig.weights.vertex_count(), n));
  if (rig.weights.bone_count() != rig.skeleton.bone_count())
    throw InputError(fmt::format("{}: weights use {} bones, skeleton has {}", rig.name,
                                 rig.weights.bone_count(), rig.skeleton.bone_count()));
  const CcmLayout& layout = rig.layout;
  if (!layout.kind.empty() && layout.kind.size() != n)
    throw InputError(fmt::format("{}: CCM layout has {} vertex kinds for {} vertices", rig.name,
                                 layout.kind.size(), n));
  if (!layout.procedural_weight.empty() && layout.procedural_weight.size() != n)
    throw InputError(fmt::format("{}: {} procedural weights for {} vertices", rig.name,
                                 layout.procedural_weight.size(), n));
  // CCM clamps the profile to [0, 1], but std::clamp passes NaN through: the bulge would
  // turn the whole procedural cluster into NaN.
  for (std::size_t v = 0; v < layout.procedural_weight.size(); ++v)
    if (!std::isfinite(layout.procedural_weight[v]))
      throw InputError(fmt::format("{}: vertex {}: procedural weight {} is not finite", rig.name, v,
                                   layout.procedural_weight[v]));
  for (std::size_t c = 0; c < layout.chains.size(); ++c)
    for (const auto v : layout.chains[c].vertices)
      if (v >= n)
        throw InputError(fmt::format("{}: chain {} refers to vertex {} of {}", rig.name, c, v, n));
  if (layout.procedural_joint >= static_cast<int>(rig.joints.size()))
    throw InputError(fmt::format("{}: procedural joint {} of {} joints", rig.name,
                                 layout.procedural_joint, rig.joints.size()));
  for (const Joint& j : rig.joints)
    if (j.child_bone < 0 || j.child_bone >= static_cast<int>(rig.skeleton.bone_count()) ||
        j.parent_bone >= static_cast<int>(rig.skeleton.bone_count()))
      throw InputError(fmt::format("{}: joint '{}' refers to a missing bone", rig.name, j.name));
}

}  // namespace ccm
