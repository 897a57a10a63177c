#pragma once
// Named animations: sequences of poses with the angle they were generated from.
#include <ccm/core/skeleton.hpp>
#include <string>
#include <vector>

namespace ccm {

struct Frame {
  double angle_deg = 0.0;  // the swept angle (bend or twist); 0 for imported clips' time
  double time_s = 0.0;     // time in an imported clip; 0 for generated sweeps
  Pose pose;
};

struct Animation {
  std::string name;
  std::vector<Frame> frames;
};

// Sweep of angles from `first_deg` to `last_deg` inclusive in `step_deg` steps (last kept
// even when the step does not divide the range). Throws InputError on step <= 0.
std::vector<double> angle_sweep(double first_deg, double last_deg, double step_deg);

// Rotates `bone` about `axis` (in the bone's local frame) by each angle; other bones rest.
// Throws InputError for a bone outside the skeleton or a zero or non-finite axis.
Animation rotation_sweep(const std::string& name, const Skeleton& skeleton, int bone,
                         const Vec3& axis, const std::vector<double>& angles_deg);

}  // namespace ccm
