#pragma once
// The paper's Fig. 1: a closed, capped tube along +x with two bones and the joint in the
// middle. Bending rotates the child bone about +z, so the inner elbow is on the +y side.
#include <ccm/core/scene.hpp>
#include <ccm/rigging/limb_layout_options.hpp>

namespace ccm {

struct CylinderParams {
  int rings = 64;       // rings along the tube (even: the joint lies between two)
  int segments = 48;    // vertices around each ring
  double length = 4.0;  // both bones are length / 2
  double radius = 0.5;
  // Weights blend smoothly over |x - joint| < this (0.7 radii). Narrower zones make the rigid
  // tubes interpenetrate early in the bend (every method, ARAP included, self-intersects from
  // 60 degrees at 0.15); much wider ones soften every elbow.
  double blend_half_width = 0.35;
  LimbLayoutOptions layout{};  // CCM's cluster groups and chains (limb_layout_options.hpp)
  double bend_first_deg = 0.0, bend_last_deg = 150.0, bend_step_deg = 10.0;
};

// Vertex index of ring i, segment j is i * segments + j; the two cap centres follow.
// Throws InputError on impossible parameters, naming the parameter (a scenario can set them).
Scene make_cylinder_scene(const CylinderParams& params = {});

}  // namespace ccm
