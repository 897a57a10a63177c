// Same inputs, same numbers, whatever the thread count: the validators' parallel parts (CGAL's
// self-intersection test, the ARAP energy sums) must not leak the schedule into the results.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <ccm/deform/lbs.hpp>
#include <ccm/validators/arap_reference.hpp>
#include <ccm/validators/frame_validator.hpp>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

struct Measured {
  FrameMetrics metrics;
  ReferenceShape reference;
};

Measured measure_with_threads(std::size_t threads) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const Rig& rig = ccm::testing::small_cylinder().rig;
  const ArapReference arap(rig);
  const FrameValidator validator(rig);
  const LinearBlendSkinning lbs(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 120.0);
  Measured out;
  out.reference = arap.solve(pose);
  out.metrics =
      validator.measure(pose, ccm::testing::deformed(lbs, rig, pose), out.reference.positions);
  return out;
}

TEST(ThreadCountIndependence, OneThreadAndManyGiveIdenticalResults) {
  const Measured one = measure_with_threads(1);
  const Measured many = measure_with_threads(4);
  EXPECT_EQ(one.reference.positions, many.reference.positions);
  EXPECT_EQ(one.reference.iterations, many.reference.iterations);
  EXPECT_EQ(one.reference.final_energy, many.reference.final_energy);
  const FrameMetrics& a = one.metrics;
  const FrameMetrics& b = many.metrics;
  ASSERT_TRUE(a.self_intersections.defined());
  EXPECT_GT(*a.self_intersections.value, 0.0);  // the parallel test has work to split
  EXPECT_EQ(a.self_intersections.value, b.self_intersections.value);
  EXPECT_EQ(a.self_intersecting_faces, b.self_intersecting_faces);
  EXPECT_EQ(a.volume.value, b.volume.value);
  EXPECT_EQ(a.hausdorff_to_reference.value, b.hausdorff_to_reference.value);
  EXPECT_EQ(a.rms_to_reference.value, b.rms_to_reference.value);
  EXPECT_EQ(a.surface_distance_rms.value, b.surface_distance_rms.value);
  EXPECT_EQ(a.surface_distance_max.value, b.surface_distance_max.value);
  EXPECT_EQ(a.joint_min_distance_ratio.value, b.joint_min_distance_ratio.value);
  EXPECT_EQ(a.max_dihedral_deg.value, b.max_dihedral_deg.value);
  EXPECT_EQ(a.edge_strain_rms.value, b.edge_strain_rms.value);
}

}  // namespace
}  // namespace ccm::validators
