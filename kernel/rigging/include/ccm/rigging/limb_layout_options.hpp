#pragma once
// Where the generated limbs (cylinder, arm) put CCM's cluster groups and chains
// (DESIGN.md section 3, "Where the groups go"; docs/ccm.md).
#include <cstdint>
#include <optional>
#include <string_view>

namespace ccm {

// Which rings carry LBS knots.
enum class KnotRule : std::uint8_t {
  // LBS knots only where LBS is right: rings whose largest weight is at least
  // LimbLayoutOptions::knot_min_weight (every `lbs_ring_stride`-th, both ends, and the ring
  // next to each joint's free region). The joint region is free.
  kRigid = 0,
  // The earlier layout: knot rings also inside the blend zone, one stride apart and
  // symmetric about the joint. Kept as the "no free joint" ablation.
  kBlendRings = 1,
};
const char* to_string(KnotRule rule);
// "rigid" or "blend_rings"; nullopt for anything else.
std::optional<KnotRule> knot_rule_from_string(std::string_view name);

struct LimbLayoutOptions {
  KnotRule knot_rule = KnotRule::kRigid;
  double knot_min_weight = 0.99;  // kRigid: a ring is rigid when its largest weight is >= this
  int lbs_ring_stride = 4;        // every k-th rigid ring is an LBS knot ring
  bool sample_cluster = true;     // the 2 x 2 inner-elbow sample; false: those vertices are free
  // Chains round the rings that hold sample vertices, from `ring_chain_reach` segments
  // beyond the sample on either side (their end knots are placed by the column chains), so
  // the sample's correction reaches its neighbours round the limb as well as along it.
  // 0 turns them off: column chains only.
  int ring_chain_reach = 6;
};

}  // namespace ccm
