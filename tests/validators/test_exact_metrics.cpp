// One case with an answer known by hand for each metric that lacked one (the volume has the
// analytic prism in test_volume.cpp, the reference distances a translated copy in
// test_reference_distances.cpp; neither tells an RMS from a mean or a max, or a surface
// distance from a vertex distance). Each test names the line of frame_validator.cpp it pins:
// change that line's arithmetic and the test fails.
#include <gtest/gtest.h>

#include <ccm/validators/frame_validator.hpp>
#include <cmath>
#include <vector>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

using ccm::testing::small_cylinder;
using ccm::testing::small_cylinder_params;

constexpr double kDeg = 180.0 / M_PI;

// k of the n vertices of the reference are d away from the frame (each in its own
// direction), the rest coincide: RMS d sqrt(k / n), max d, both in limb radii.
// Pins `m.rms_to_reference = Metric::of(std::sqrt(sum_sq / n) / unit)` and
// `m.max_to_reference = Metric::of(max_d / unit)`.
TEST(ExactMetrics, RmsAndMaxToReferenceWhenKOfNVerticesMove) {
  const Rig& rig = small_cylinder().rig;
  ValidatorOptions options;
  options.compute_hausdorff = false;
  const FrameValidator validator(rig, options);
  const std::size_t n = rig.bind_mesh.vertex_count();
  const std::size_t k = 10;
  const double d = 0.2;  // scene units; the limb radius is 0.5
  std::vector<Vec3> reference = rig.bind_mesh.positions;
  for (std::size_t i = 0; i < k; ++i)
    reference[37 * i + 5] += d * Vec3(1.0, 2.0 * i, -3.0 + i).normalized();
  const FrameMetrics m = validator.measure(Pose::identity(2), rig.bind_mesh.positions, reference);
  ASSERT_TRUE(m.rms_to_reference.defined()) << m.rms_to_reference.reason;
  ASSERT_TRUE(m.max_to_reference.defined()) << m.max_to_reference.reason;
  EXPECT_NEAR(*m.rms_to_reference.value,
              d * std::sqrt(static_cast<double>(k) / static_cast<double>(n)) / rig.limb_radius,
              1e-12);
  EXPECT_NEAR(*m.max_to_reference.value, d / rig.limb_radius, 1e-12);
}

// The tube turned by one segment (2 pi / 24) about its own axis is the same surface with
// every ring vertex moved along a chord 2 r sin(pi / 24) (the cap centres sit on the axis and
// stay): the vertex distances see the chord, the surface distance sees nothing. Pins that
// hausdorff_to_reference is CGAL's surface distance (`std::min(hausdorff,
// frame.symmetric_hausdorff(ref, error_bound))`) and not the vertex bound beside it.
TEST(ExactMetrics, HausdorffOfTheTubeTurnedByOneSegmentIsZero) {
  const Rig& rig = small_cylinder().rig;
  const CylinderParams p = small_cylinder_params();
  ValidatorOptions options;
  const FrameValidator validator(rig, options);
  const Eigen::AngleAxisd turn(2.0 * M_PI / p.segments, Vec3::UnitX());
  std::vector<Vec3> reference;
  for (const Vec3& v : rig.bind_mesh.positions) reference.push_back(turn * v);
  const FrameMetrics m = validator.measure(Pose::identity(2), rig.bind_mesh.positions, reference);
  const double chord = 2.0 * p.radius * std::sin(M_PI / p.segments) / rig.limb_radius;
  const double ring_vertices = static_cast<double>(p.rings * p.segments);
  ASSERT_TRUE(m.max_to_reference.defined()) << m.max_to_reference.reason;
  EXPECT_NEAR(*m.max_to_reference.value, chord, 1e-12);
  EXPECT_NEAR(*m.rms_to_reference.value, chord * std::sqrt(ring_vertices / (ring_vertices + 2.0)),
              1e-12);
  ASSERT_TRUE(m.hausdorff_to_reference.defined()) << m.hausdorff_to_reference.reason;
  EXPECT_LE(*m.hausdorff_to_reference.value, options.hausdorff_error_bound);
}

// A closed linear map scales every volume by its determinant: x by 1.5 and y by 0.8 give a
// ratio of 1.2 on the closed tube (test_volume.cpp has the capped tube scaled by 2).
// Pins `m.volume_ratio = Metric::of(volume / *s.bind_volume.value, ...)`.
TEST(ExactMetrics, VolumeRatioOfAnAnisotropicScaleIsItsDeterminant) {
  const Rig& rig = small_cylinder().rig;
  ValidatorOptions options;
  options.compute_hausdorff = false;
  const FrameValidator validator(rig, options);
  std::vector<Vec3> frame = rig.bind_mesh.positions;
  for (Vec3& v : frame) v = Vec3(1.5 * v.x(), 0.8 * v.y(), v.z());
  const FrameMetrics m = validator.measure(Pose::identity(2), frame);
  ASSERT_TRUE(m.volume_ratio.defined()) << m.volume_ratio.reason;
  EXPECT_NEAR(*m.volume_ratio.value, 1.2, 1e-12);
  const double prism = ccm::testing::analytic_prism_volume(small_cylinder_params());
  EXPECT_NEAR(*m.volume.value, 1.2 * prism, 1e-9 * prism);
}

// The tube scaled radially (y and z) by 0.6 about its axis: the elbow centre is on the axis,
// its nearest surface is the prism's wall at the apothem (the caps are 4 radii away), so the
// distance ratio is 0.6 exactly. Pins `jm.min_distance_ratio = Metric::of(distances[k] /
// jb.bind_distance)` on the real rig.
TEST(ExactMetrics, JointDistanceRatioOfARadiallyScaledTubeIsTheScale) {
  const Rig& rig = small_cylinder().rig;
  ValidatorOptions options;
  options.compute_hausdorff = false;
  const FrameValidator validator(rig, options);
  std::vector<Vec3> frame = rig.bind_mesh.positions;
  for (Vec3& v : frame) v = Vec3(v.x(), 0.6 * v.y(), 0.6 * v.z());
  const FrameMetrics m = validator.measure(Pose::identity(2), frame);
  ASSERT_TRUE(m.joint_min_distance_ratio.defined()) << m.joint_min_distance_ratio.reason;
  EXPECT_NEAR(*m.joint_min_distance_ratio.value, 0.6, 1e-12);
  ASSERT_EQ(m.joints.size(), 1u);
  EXPECT_NEAR(*m.joints[0].min_distance_ratio.value, 0.6, 1e-12);
}

// The corner tetrahedron 0 = origin, 1 = x, 2 = y, 3 = h z, flattened from h = 1 to 1/4 by
// moving vertex 3 alone. Outward normals: (0,0,-1) for 021, (0,-1,0) for 013, (-1,0,0) for
// 032, (h,h,1) for 123. Everything below follows from them by hand.
Mesh corner_tetrahedron(double h) {
  Mesh mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, h}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return mesh;
}

Rig tetrahedron_rig() {
  Rig rig = ccm::testing::single_bone_rig(corner_tetrahedron(1.0), "corner-tetrahedron");
  // Joint a: region |x - 0.1| < 0.5 holds vertices 0, 2, 3, so its edges are 02, 03, 23.
  // Joint b: region |z - 0.1| < 0.5 holds vertices 0, 1, 2, so its edges are 01, 02, 12.
  Joint a;
  a.name = "a";
  a.parent_bone = 0;
  a.centre = Vec3(0.1, 0.1, 0.1);
  a.limb_axis = Vec3::UnitX();
  a.region_half_width = 0.5;
  Joint b = a;
  b.name = "b";
  b.centre = Vec3(0.2, 0.2, 0.1);
  b.limb_axis = Vec3::UnitZ();
  rig.joints = {a, b};
  return rig;
}

// The fold angle is the angle between the two outward normals (0 flat, 180 folded onto
// itself), the largest over the joint's region edges, the largest over the joints.
// Flattened to h = 1/4: edges 01, 02, 03 fold by 90; edges 13 and 23 by acos(-h / sqrt(2h^2 +
// 1)) = 103.6; edge 12 by acos(-1 / sqrt(2h^2 + 1)) = 160.5. So joint a (02, 03, 23) reads
// 103.6 and joint b (01, 02, 12) 160.5. Pins `std::acos(c) * kRadToDeg` (the interior angle
// would read 76.4), the region filter `inside(...)` (without it joint a reads 160.5), and
// the summary's max over joints.
TEST(ExactMetrics, DihedralOfAFlattenedTetrahedronPerJointRegion) {
  const Rig rig = tetrahedron_rig();
  ValidatorOptions options;
  options.compute_hausdorff = false;
  const FrameValidator validator(rig, options);
  const double h = 0.25;
  const std::vector<Vec3> frame = corner_tetrahedron(h).positions;
  const FrameMetrics m = validator.measure(Pose::identity(1), frame);
  const double side = std::acos(-h / std::sqrt(2.0 * h * h + 1.0)) * kDeg;
  const double base = std::acos(-1.0 / std::sqrt(2.0 * h * h + 1.0)) * kDeg;
  ASSERT_EQ(m.joints.size(), 2u);
  ASSERT_TRUE(m.joints[0].max_dihedral_deg.defined()) << m.joints[0].max_dihedral_deg.reason;
  ASSERT_TRUE(m.joints[1].max_dihedral_deg.defined()) << m.joints[1].max_dihedral_deg.reason;
  EXPECT_NEAR(*m.joints[0].max_dihedral_deg.value, side, 1e-9);
  EXPECT_NEAR(*m.joints[1].max_dihedral_deg.value, base, 1e-9);
  ASSERT_TRUE(m.max_dihedral_deg.defined()) << m.max_dihedral_deg.reason;
  EXPECT_NEAR(*m.max_dihedral_deg.value, base, 1e-9);
  // In the bind pose (h = 1) both read acos(-1 / sqrt 3) = 125.3 (edge 23 for a, 12 for b).
  const FrameMetrics bind = validator.measure(Pose::identity(1), rig.bind_mesh.positions);
  EXPECT_NEAR(*bind.max_dihedral_deg.value, std::acos(-1.0 / std::sqrt(3.0)) * kDeg, 1e-9);
}

// The same flattening, seen from the joint centres. Bind (h = 1): both centres are 0.1 from
// the face z = 0, nearer than any other face. At h = 1/4 face 123 is the plane x + y + 4z = 1
// (unit normal (1,1,4) / sqrt 18), whose foot points lie inside the face: a is 0.4 / sqrt 18
// away, b 0.2 / sqrt 18, both nearer than their 0.1 to z = 0. Ratios 4 / sqrt 18 = 0.943 and
// 2 / sqrt 18 = 0.471; the summary is the smaller. Pins `distances[k] / jb.bind_distance`
// per joint and the summary's min over joints.
TEST(ExactMetrics, JointDistanceRatiosOfAFlattenedTetrahedron) {
  const Rig rig = tetrahedron_rig();
  ValidatorOptions options;
  options.compute_hausdorff = false;
  const FrameValidator validator(rig, options);
  const FrameMetrics m = validator.measure(Pose::identity(1), corner_tetrahedron(0.25).positions);
  ASSERT_EQ(m.joints.size(), 2u);
  ASSERT_TRUE(m.joints[0].min_distance_ratio.defined()) << m.joints[0].min_distance_ratio.reason;
  ASSERT_TRUE(m.joints[1].min_distance_ratio.defined()) << m.joints[1].min_distance_ratio.reason;
  EXPECT_NEAR(*m.joints[0].min_distance_ratio.value, 4.0 / std::sqrt(18.0), 1e-12);
  EXPECT_NEAR(*m.joints[1].min_distance_ratio.value, 2.0 / std::sqrt(18.0), 1e-12);
  ASSERT_TRUE(m.joint_min_distance_ratio.defined()) << m.joint_min_distance_ratio.reason;
  EXPECT_NEAR(*m.joint_min_distance_ratio.value, 2.0 / std::sqrt(18.0), 1e-12);
}

// The same flattening, seen from the edges: 01, 02, 12 keep their length; 03 goes from 1 to
// 1/4 (strain 3/4); 13 and 23 from sqrt 2 to sqrt(1 + 1/16) (strain 1 - sqrt(17/32) = 0.271).
// Every edge is shortened, so a strain without the absolute value would read a max of 0.
// Pins `std::abs(l / s.rest_length[e] - 1.0)`, the max, and the RMS over all 6 edges.
TEST(ExactMetrics, EdgeStrainOfAFlattenedTetrahedron) {
  const Rig rig = tetrahedron_rig();
  ValidatorOptions options;
  options.compute_hausdorff = false;
  const FrameValidator validator(rig, options);
  const FrameMetrics m = validator.measure(Pose::identity(1), corner_tetrahedron(0.25).positions);
  const double slant = 1.0 - std::sqrt(17.0 / 32.0);
  ASSERT_TRUE(m.edge_strain_max.defined()) << m.edge_strain_max.reason;
  ASSERT_TRUE(m.edge_strain_rms.defined()) << m.edge_strain_rms.reason;
  EXPECT_NEAR(*m.edge_strain_max.value, 0.75, 1e-12);
  EXPECT_NEAR(*m.edge_strain_rms.value, std::sqrt((0.75 * 0.75 + 2.0 * slant * slant) / 6.0),
              1e-12);
}

}  // namespace
}  // namespace ccm::validators
