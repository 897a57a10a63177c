// The shape distance (surface_distance.hpp, FrameValidator's surface_distance_*) on shapes
// whose distances are known by hand: spheres of radius 1 and 1.1, a plane moved along its
// normal and within itself, a spike raised from a flat fan (the two directions differ), a
// tube slid along its axis; and the same numbers whatever the thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/validators/arap_reference.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <ccm/validators/surface_distance.hpp>
#include <cmath>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

// A UV sphere of radius 1: two poles and `rings` x `segments` vertices between them.
Mesh unit_sphere(int rings, int segments) {
  Mesh m;
  m.positions.push_back(Vec3(0.0, 0.0, 1.0));
  for (int r = 1; r <= rings; ++r) {
    const double theta = M_PI * r / (rings + 1);
    for (int s = 0; s < segments; ++s) {
      const double phi = 2.0 * M_PI * s / segments;
      m.positions.push_back(
          Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
    }
  }
  m.positions.push_back(Vec3(0.0, 0.0, -1.0));
  const auto at = [&](int r, int s) {
    return static_cast<std::uint32_t>(1 + (r - 1) * segments + (s % segments));
  };
  const auto south = static_cast<std::uint32_t>(m.positions.size() - 1);
  for (int s = 0; s < segments; ++s) {
    m.triangles.push_back({0, at(1, s), at(1, s + 1)});
    for (int r = 1; r < rings; ++r) {
      m.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      m.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
    m.triangles.push_back({at(rings, s), south, at(rings, s + 1)});
  }
  return m;
}

// A flat n x n grid of unit squares in z = 0, two triangles each.
Mesh grid(int n) {
  Mesh m;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) m.positions.push_back(Vec3(x, y, 0.0));
  const auto at = [&](int x, int y) { return static_cast<std::uint32_t>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      m.triangles.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      m.triangles.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  return m;
}

double max_of(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}
double min_of(const std::vector<double>& v) {
  return *std::min_element(v.begin(), v.end());
}

// Sphere A (radius 1) against B = 1.1 A, the same faces. B's vertices lie outside A, each
// with A's own vertex as its nearest point (a sphere's tangent plane there supports A): 0.1
// exactly. A's vertices lie inside B, nearer to B's faces than to its vertices: 0.1 times the
// cosine of the faces' tilt, so a little under 0.1 (within 1 - cos of the largest angle
// between a vertex and a face normal around it).
TEST(SurfaceDistance, SphereAndTheSameSphereTenPercentLarger) {
  const Mesh a = unit_sphere(40, 64);
  std::vector<Vec3> b = a.positions;
  for (Vec3& p : b) p *= 1.1;
  const SurfaceDistances shape(a.triangles, a.vertex_count());
  const std::vector<double> outward = shape.to_surface(b, a.positions);
  EXPECT_NEAR(min_of(outward), 0.1, 1e-12);
  EXPECT_NEAR(max_of(outward), 0.1, 1e-12);
  const std::vector<double> inward = shape.to_surface(a.positions, b);
  double tilt = 0.0;  // the largest angle between a vertex's direction and its faces' normals
  for (const Triangle& t : a.triangles) {
    const Vec3 n = (a.positions[t[1]] - a.positions[t[0]])
                       .cross(a.positions[t[2]] - a.positions[t[0]])
                       .normalized();
    for (const std::uint32_t v : t)
      tilt = std::max(tilt, std::acos(std::min(1.0, std::abs(n.dot(a.positions[v])))));
  }
  EXPECT_LE(max_of(inward), 0.1 + 1e-12);
  EXPECT_GE(min_of(inward), 0.1 * std::cos(tilt) - 1e-12);
  EXPECT_LT(min_of(inward), 0.1 - 1e-6);  // the two directions differ, as they should
  const SurfaceDistance both = shape.symmetric(a.positions, b);
  EXPECT_NEAR(both.max, 0.1, 1e-12);
  EXPECT_LE(both.rms, 0.1 + 1e-12);
  EXPECT_GE(both.rms, 0.1 * std::cos(tilt) - 1e-12);
}

// A plane moved by 0.3 along its normal: every vertex of either is 0.3 from the other (its
// foot is the other's own vertex). Slid within itself by less than a cell, its interior
// vertices stay on the other plane (0), only the border ones leave it.
TEST(SurfaceDistance, TranslatedPlane) {
  const Mesh plane = grid(8);
  const SurfaceDistances shape(plane.triangles, plane.vertex_count());
  std::vector<Vec3> lifted = plane.positions;
  for (Vec3& p : lifted) p.z() += 0.3;
  const SurfaceDistance up = shape.symmetric(plane.positions, lifted);
  EXPECT_NEAR(up.rms, 0.3, 1e-12);
  EXPECT_NEAR(up.max, 0.3, 1e-12);

  std::vector<Vec3> slid = plane.positions;
  for (Vec3& p : slid) p += Vec3(0.25, 0.0, 0.0);
  const std::vector<double> d = shape.to_surface(slid, plane.positions);
  for (std::size_t v = 0; v < d.size(); ++v) {
    const bool off_the_edge = plane.positions[v].x() == 8.0;  // moved 0.25 beyond x = 8
    EXPECT_NEAR(d[v], off_the_edge ? 0.25 : 0.0, 1e-12) << v;
  }
}

// A hexagonal fan (centre + six rim vertices at radius 1) flat, and with its centre raised to
// h = 1. From the raised one down: the apex is 1 from the flat fan, the rim 0. From the flat
// one up: its centre is h d / sqrt(h^2 + d^2) from each face of the tent (d = cos 30 degrees,
// the centre's distance to a rim edge; the foot lies on the face), the rim 0. So the
// directions differ, and the area weights are each fan's own: a third of its area on the
// centre, and a third of each face's on the rim vertices.
TEST(SurfaceDistance, RaisedFanBothDirectionsAndAreaWeights) {
  Mesh flat;
  flat.positions.push_back(Vec3::Zero());
  for (int k = 0; k < 6; ++k)
    flat.positions.push_back(Vec3(std::cos(k * M_PI / 3.0), std::sin(k * M_PI / 3.0), 0.0));
  for (std::uint32_t k = 0; k < 6; ++k) flat.triangles.push_back({0, 1 + k, 1 + (k + 1) % 6});
  std::vector<Vec3> raised = flat.positions;
  raised[0].z() = 1.0;
  const SurfaceDistances shape(flat.triangles, flat.vertex_count());
  const double d = std::cos(M_PI / 6.0);
  const double up = d / std::sqrt(1.0 + d * d);
  const std::vector<double> from_flat = shape.to_surface(flat.positions, raised);
  const std::vector<double> from_raised = shape.to_surface(raised, flat.positions);
  EXPECT_NEAR(from_flat[0], up, 1e-12);
  EXPECT_NEAR(from_raised[0], 1.0, 1e-12);
  for (std::size_t v = 1; v < 7; ++v) {
    EXPECT_NEAR(from_flat[v], 0.0, 1e-12);
    EXPECT_NEAR(from_raised[v], 0.0, 1e-12);
  }
  const double flat_area = 6.0 * std::sqrt(3.0) / 4.0;
  const double tent_area = 6.0 * 0.5 * std::sqrt(1.0 + d * d);  // rim edges of length 1
  const double expected_rms =
      std::sqrt((flat_area / 3.0 * up * up + tent_area / 3.0) / (flat_area + tent_area));
  const SurfaceDistance both = shape.symmetric(flat.positions, raised);
  EXPECT_NEAR(both.rms, expected_rms, 1e-12);
  EXPECT_NEAR(both.max, 1.0, 1e-12);
  // Symmetric in its arguments: the directions are both counted.
  const SurfaceDistance swapped = shape.symmetric(raised, flat.positions);
  EXPECT_EQ(swapped.rms, both.rms);
  EXPECT_EQ(swapped.max, both.max);
}

TEST(SurfaceDistance, RejectsMismatchedInput) {
  const Mesh plane = grid(2);
  EXPECT_THROW(SurfaceDistances(plane.triangles, 3), LogicError);
  const SurfaceDistances shape(plane.triangles, plane.vertex_count());
  EXPECT_THROW(shape.to_surface(plane.positions, std::vector<Vec3>(2)), LogicError);
}

// The frame metrics: a tube slid 0.05 along its axis (less than a ring's spacing) is the same
// shape but for its caps. Vertex to vertex, every vertex is 0.05 away; in shape distance only
// the cap vertices are (each 0.05 from the other cap's plane), the side ones 0.
TEST(SurfaceDistance, FrameMetricsOfATubeSlidAlongItsAxis) {
  const Rig& rig = ccm::testing::small_cylinder().rig;
  const FrameValidator validator(rig);
  std::vector<Vec3> slid = rig.bind_mesh.positions;
  const double shift = 0.05 * rig.limb_radius;
  for (Vec3& p : slid) p.x() += shift;
  const FrameMetrics m =
      validator.measure(Pose::identity(rig.skeleton.bone_count()), slid, rig.bind_mesh.positions);
  ASSERT_TRUE(m.surface_distance_rms.defined()) << m.surface_distance_rms.reason;
  ASSERT_TRUE(m.surface_distance_max.defined());
  EXPECT_NEAR(*m.rms_to_reference.value, 0.05, 1e-12);
  EXPECT_NEAR(*m.surface_distance_max.value, 0.05, 1e-12);
  EXPECT_LT(*m.surface_distance_rms.value, 0.5 * *m.rms_to_reference.value);
  EXPECT_GT(*m.surface_distance_rms.value, 0.0);
  // The same shape: 0.
  const FrameMetrics same = validator.measure(Pose::identity(rig.skeleton.bone_count()),
                                              rig.bind_mesh.positions, rig.bind_mesh.positions);
  EXPECT_EQ(*same.surface_distance_rms.value, 0.0);
  EXPECT_EQ(*same.surface_distance_max.value, 0.0);
  // No reference: null with the reason, as the vertex-to-vertex figures.
  const FrameMetrics none = validator.measure(Pose::identity(rig.skeleton.bone_count()), slid);
  EXPECT_FALSE(none.surface_distance_rms.defined());
  EXPECT_EQ(none.surface_distance_rms.reason, none.rms_to_reference.reason);
}

// Bit for bit the same per-vertex distances and sums with one thread and with four, on an
// LBS frame against a surface ARAP reference (distances of every size, work to split).
TEST(SurfaceDistance, ThreadCountIndependent) {
  const Rig& rig = ccm::testing::default_cylinder().rig;
  const Pose pose = ccm::testing::bend_pose(rig, 90.0);
  const LinearBlendSkinning lbs(rig);
  const std::vector<Vec3> frame = ccm::testing::deformed(lbs, rig, pose);
  const std::vector<Vec3> reference = ArapReference(rig).solve(pose).positions;
  const SurfaceDistances shape(rig.bind_mesh.triangles, rig.bind_mesh.vertex_count());
  const auto with_threads = [&](std::size_t threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return std::pair(shape.to_surface(frame, reference), shape.symmetric(frame, reference));
  };
  const auto one = with_threads(1);
  const auto four = with_threads(4);
  EXPECT_GT(max_of(one.first), 0.01);
  EXPECT_EQ(one.first, four.first);
  EXPECT_EQ(one.second.rms, four.second.rms);
  EXPECT_EQ(one.second.max, four.second.max);
}

}  // namespace
}  // namespace ccm::validators
