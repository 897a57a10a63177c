// ccm-validation-timing: the figures of docs/validators.md. For the default cylinder and arm
// it times one LBS frame, one ARAP reference solve and one full validation (all metrics, with
// and without the Hausdorff distance) at each bend angle, and prints the metrics of every
// method against the ARAP reference. Not a test: nothing here is asserted.
//   usage: ccm-validation-timing [repeats=5]
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/deform/ccm.hpp>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/deform/psd.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <ccm/validators/arap_reference.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <ccm/validators/surface_distance.hpp>
#include <chrono>
#include <cstdlib>
#include <functional>
#include <memory>
#include <vector>

namespace {

using namespace ccm;
using Clock = std::chrono::steady_clock;

// Median wall time of `repeats` calls, in milliseconds.
double median_ms(int repeats, const std::function<void()>& work) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    work();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

std::string show(const validators::Metric& m, int precision = 4) {
  return m.defined() ? fmt::format("{:.{}f}", *m.value, precision) : std::string("null");
}

Pose pose_at(const Animation& bend, double angle) {
  for (const Frame& f : bend.frames)
    if (std::abs(f.angle_deg - angle) < 1e-9) return f.pose;
  throw ccm::InputError(fmt::format("no frame at {} degrees", angle));
}

void run(const Scene& scene, int repeats) {
  const Rig& rig = scene.rig;
  const Animation& bend = *scene.find_animation("bend");
  const validators::FrameValidator validator(rig);
  validators::ValidatorOptions no_hausdorff;
  no_hausdorff.compute_hausdorff = false;
  const validators::FrameValidator quick_validator(rig, no_hausdorff);
  const validators::ArapReference arap(rig);
  fmt::print("\n== {}: {} vertices, {} triangles, {} ARAP control vertices\n", scene.name,
             rig.bind_mesh.vertex_count(), rig.bind_mesh.triangle_count(),
             arap.control_vertices().size());

  const std::vector<double> angles = {0, 30, 60, 90, 120, 150};
  std::vector<std::vector<Vec3>> reference(angles.size());
  const LinearBlendSkinning lbs(rig);
  std::vector<Vec3> frame(rig.bind_mesh.vertex_count());
  const validators::SurfaceDistances shape_distance(rig.bind_mesh.triangles,
                                                    rig.bind_mesh.vertex_count());
  fmt::print("{:>5} {:>9} {:>10} {:>6} {:>10} {:>12} {:>14} {:>12}\n", "angle", "lbs_ms", "arap_ms",
             "iters", "arap_dE", "validate_ms", "no_hausd_ms", "shape_ms");
  for (std::size_t a = 0; a < angles.size(); ++a) {
    const Pose pose = pose_at(bend, angles[a]);
    const auto t0 = Clock::now();
    const validators::ReferenceShape shape = arap.solve(pose);  // first solve: not cached
    const double arap_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    reference[a] = shape.positions;
    const double lbs_ms = median_ms(repeats, [&] { lbs.deform(pose, frame); });
    const double validate_ms =
        median_ms(repeats, [&] { validator.measure(pose, frame, reference[a]); });
    const double quick_ms =
        median_ms(repeats, [&] { quick_validator.measure(pose, frame, reference[a]); });
    // The shape distance alone (part of both validations above).
    const double shape_ms =
        median_ms(repeats, [&] { shape_distance.symmetric(frame, reference[a]); });
    fmt::print("{:>5.0f} {:>9.3f} {:>10.1f} {:>6} {:>10.2e} {:>12.2f} {:>14.2f} {:>12.2f}\n",
               angles[a], lbs_ms, arap_ms, shape.iterations, shape.final_energy_change, validate_ms,
               quick_ms, shape_ms);
  }

  // The methods as the reports build them: PSD samples and CCM's elbow sample are the ARAP
  // reference shapes at their poses.
  auto sample = [&](double angle) {
    ShapeSample s;
    s.pose = pose_at(bend, angle);
    s.positions = arap.solve(s.pose).positions;
    return s;
  };
  std::vector<std::unique_ptr<Deformer>> methods;
  methods.push_back(std::make_unique<LinearBlendSkinning>(rig));
  methods.push_back(std::make_unique<DualQuaternionSkinning>(rig));
  methods.push_back(std::make_unique<PoseSpaceDeformation>(
      rig, std::vector<ShapeSample>{sample(40), sample(90), sample(130)}));
  methods.push_back(std::make_unique<ControlClusterMethod>(rig, CcmParams{},
                                                           std::vector<ShapeSample>{sample(90)}));
  fmt::print("{:>6} {:>5} {:>12} {:>8} {:>8} {:>10} {:>9} {:>9}\n", "method", "angle",
             "volume_ratio", "self_int", "rms_ref", "hausd_ref", "joint_min", "dihedral");
  for (const auto& method : methods) {
    for (std::size_t a = 0; a < angles.size(); ++a) {
      if (angles[a] == 30) continue;
      const Pose pose = pose_at(bend, angles[a]);
      method->deform(pose, frame);
      const validators::FrameMetrics m = validator.measure(pose, frame, reference[a]);
      fmt::print("{:>6} {:>5.0f} {:>12} {:>8} {:>8} {:>10} {:>9} {:>9}\n", method->name(),
                 angles[a], show(m.volume_ratio), show(m.self_intersections, 0),
                 show(m.rms_to_reference), show(m.hausdorff_to_reference),
                 show(m.joint_min_distance_ratio), show(m.max_dihedral_deg, 1));
    }
  }
  for (std::size_t a = 0; a < angles.size(); ++a) {
    if (angles[a] == 30) continue;
    const validators::FrameMetrics m =
        validator.measure(pose_at(bend, angles[a]), reference[a], reference[a]);
    fmt::print("{:>6} {:>5.0f} {:>12} {:>8} {:>8} {:>10} {:>9} {:>9}\n", "arap", angles[a],
               show(m.volume_ratio), show(m.self_intersections, 0), show(m.rms_to_reference),
               show(m.hausdorff_to_reference), show(m.joint_min_distance_ratio),
               show(m.max_dihedral_deg, 1));
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    run(make_cylinder_scene(), repeats);
    run(make_arm_scene(), repeats);
  } catch (const std::exception& e) {
    fmt::print(stderr, "ccm-validation-timing: {}\n", e.what());
    return 1;
  }
  return 0;
}
