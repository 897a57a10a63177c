#pragma once
// An arm: upper arm, forearm and hand along +x; tapered, slightly elliptic cross-sections
// with a biceps profile on the flexion (+y) side. Bend at the elbow about +z, twist at the
// wrist about the forearm axis (the candy-wrapper case).
#include <ccm/core/scene.hpp>
#include <ccm/rigging/limb_layout_options.hpp>

namespace ccm {

struct ArmParams {
  int rings = 96;
  int segments = 48;
  double upper_length = 3.0, forearm_length = 2.6, hand_length = 1.0;
  double shoulder_radius = 0.55, elbow_radius = 0.42, wrist_radius = 0.30, hand_radius = 0.32;
  double ellipticity = 0.85;    // z radius over y radius
  double biceps_height = 0.08;  // extra radius at the biceps peak
  double elbow_blend_half_width = 0.3, wrist_blend_half_width = 0.3;  // see CylinderParams
  LimbLayoutOptions layout{};  // CCM's cluster groups and chains (limb_layout_options.hpp)
  double bend_first_deg = 0.0, bend_last_deg = 150.0, bend_step_deg = 10.0;
  double twist_first_deg = 0.0, twist_last_deg = 180.0, twist_step_deg = 15.0;
};

// Animations: "bend" (elbow), "twist" (wrist), "bend+twist" (both, in step). Throws
// InputError on impossible parameters, naming the parameter (a scenario can set them).
Scene make_arm_scene(const ArmParams& params = {});

}  // namespace ccm
