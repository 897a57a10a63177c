#include <ccm/rigging/limb_layout_options.hpp>

namespace ccm {

const char* to_string(KnotRule rule) {
  switch (rule) {
    case KnotRule::kRigid:
      return "rigid";
    case KnotRule::kBlendRings:
      return "blend_rings";
  }
  return "rigid";
}

std::optional<KnotRule> knot_rule_from_string(std::string_view name) {
  if (name == "rigid") return KnotRule::kRigid;
  if (name == "blend_rings") return KnotRule::kBlendRings;
  return std::nullopt;
}

}  // namespace ccm
