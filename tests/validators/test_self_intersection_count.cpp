// The self-intersection count is checked against an independent brute force: every pair of
// faces through CGAL's exact kernel, with the topological rule of CGAL's documentation
// (PMP::self_intersections: "two faces are said to intersect if the corresponding triangles
// intersect and the intersection is not an edge nor a vertex incident to both faces")
// written here from that definition, not from CGAL's implementation:
//   - faces sharing no vertex intersect iff their triangles intersect (touching counts);
//   - faces sharing one vertex v intersect iff their intersection is more than the point v;
//   - faces sharing an edge e intersect iff their intersection is more than the segment e
//     (it can only be more when they are coplanar and overlap: a fold onto itself).
// The two sharing cases construct the intersection exactly (EPECK) and look at its kind,
// unless one face's own vertices lie strictly on one side of the other's plane (then it can
// meet that plane only in what they share). CGAL's self_intersections instead tests the
// opposite edges against the other triangle and the coplanar orientation of the fourth
// vertex, so the two routes share only the kernel.
// The validator's count and face list must EQUAL the brute force's on meshes that intersect
// in known ways; the two-triangle cases and the rod through a box also state the answer by
// hand. These pin frame_validator.cpp's `m.self_intersections = Metric::of(si.pairs)` and
// `m.self_intersecting_faces = std::move(si.faces)`, and surface_geometry.cpp's pair loop
// and face mapping: a halved, doubled or deduplicated-by-face count fails here.
//
// The validator runs CGAL's own steps with a certificate in front of CGAL's pair test
// (surface_geometry.cpp); the last tests hold its pairs equal to PMP::self_intersections
// itself, one for one, on the sweeps the suite measures.
//
// This is the one test translation unit that compiles CGAL (its exact kernel, and
// PMP::self_intersections for the comparison): keep it so.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/intersections.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <ccm/deform/dqs.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <cstdint>
#include <set>
#include <span>
#include <utility>
#include <vector>

#include "validator_fixtures.hpp"

namespace ccm::validators {
namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel;

struct BruteForce {
  std::size_t pairs = 0;
  std::vector<std::uint32_t> faces;  // ascending, unique
};

// The vertices two triangles have in common, by index (the mesh's topology, as CGAL's
// halfedge structure sees it), not by position.
int shared_vertices(const Triangle& a, const Triangle& b, std::uint32_t& one) {
  int shared = 0;
  for (const std::uint32_t u : a)
    for (const std::uint32_t w : b)
      if (u == w) {
        one = u;
        ++shared;
      }
  return shared;
}

// True when the vertices of `other` that `face` lacks all lie strictly on one side of the
// plane of `face`: `other` then meets that plane only in what the two share (a point of
// `other` off the shared vertex or edge has a positive weight on those vertices), so the
// pair cannot intersect beyond it. An exact shortcut past the construction below, which would
// give the same answer more slowly; faces folded onto or through each other still take it.
bool off_the_plane(const std::vector<Exact::Point_3>& points, const Triangle& face,
                   const Triangle& other) {
  CGAL::Orientation side = CGAL::COPLANAR;
  for (const std::uint32_t w : other) {
    if (std::find(face.begin(), face.end(), w) != face.end()) continue;
    const CGAL::Orientation o =
        CGAL::orientation(points[face[0]], points[face[1]], points[face[2]], points[w]);
    if (o == CGAL::COPLANAR || (side != CGAL::COPLANAR && o != side)) return false;
    side = o;
  }
  return true;
}

BruteForce brute_force_self_intersections(std::span<const Triangle> triangles,
                                          std::span<const Vec3> positions) {
  std::vector<Exact::Point_3> points;
  points.reserve(positions.size());
  for (const Vec3& p : positions) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<Exact::Triangle_3> exact;
  // Bounding boxes in doubles are exact (the corners are input coordinates), so a pair whose
  // closed boxes are disjoint cannot intersect: skipping it only saves time.
  std::vector<std::array<double, 6>> boxes;
  for (const Triangle& t : triangles) {
    exact.emplace_back(points[t[0]], points[t[1]], points[t[2]]);
    EXPECT_FALSE(exact.back().is_degenerate()) << "the cases here have no degenerate face";
    std::array<double, 6> box{};
    for (int k = 0; k < 3; ++k) {
      box[k] = std::min({positions[t[0]][k], positions[t[1]][k], positions[t[2]][k]});
      box[k + 3] = std::max({positions[t[0]][k], positions[t[1]][k], positions[t[2]][k]});
    }
    boxes.push_back(box);
  }
  BruteForce result;
  std::vector<bool> in_pair(triangles.size(), false);
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (std::size_t j = i + 1; j < triangles.size(); ++j) {
      const auto& bi = boxes[i];
      const auto& bj = boxes[j];
      if (bi[3] < bj[0] || bj[3] < bi[0] || bi[4] < bj[1] || bj[4] < bi[1] || bi[5] < bj[2] ||
          bj[5] < bi[2])
        continue;
      std::uint32_t v = 0;
      const int shared = shared_vertices(triangles[i], triangles[j], v);
      bool intersect = false;
      if (shared == 0) {
        intersect = CGAL::do_intersect(exact[i], exact[j]);
      } else if (off_the_plane(points, triangles[i], triangles[j]) ||
                 off_the_plane(points, triangles[j], triangles[i])) {
        intersect = false;
      } else {
        const auto x = CGAL::intersection(exact[i], exact[j]);
        // Two faces with a common vertex always meet at least there.
        EXPECT_TRUE(x.has_value()) << "faces " << i << ", " << j;
        if (!x) continue;
        if (shared == 1) {
          const Exact::Point_3* point = boost::get<Exact::Point_3>(&*x);
          if (point) {
            EXPECT_EQ(*point, points[v]) << "faces " << i << ", " << j;
          }
          intersect = point == nullptr;
        } else {
          EXPECT_EQ(shared, 2) << "faces " << i << ", " << j << " repeat a triangle";
          intersect = boost::get<Exact::Segment_3>(&*x) == nullptr;
        }
      }
      if (intersect) {
        ++result.pairs;
        in_pair[i] = in_pair[j] = true;
      }
    }
  for (std::size_t f = 0; f < triangles.size(); ++f)
    if (in_pair[f]) result.faces.push_back(static_cast<std::uint32_t>(f));
  return result;
}

// Measures `frame` of `rig` and checks count and faces against the brute force; returns the
// count for the caller's own expectations.
std::size_t expect_count_equals_brute_force(const Rig& rig, const Pose& pose,
                                            std::span<const Vec3> frame,
                                            ValidatorOptions options = {}) {
  options.compute_hausdorff = false;  // not needed here; keeps the test fast
  const FrameValidator validator(rig, options);
  const FrameMetrics m = validator.measure(pose, frame);
  const BruteForce expected = brute_force_self_intersections(rig.bind_mesh.triangles, frame);
  EXPECT_TRUE(m.self_intersections.defined()) << m.self_intersections.reason;
  if (!m.self_intersections.defined()) return 0;
  EXPECT_EQ(*m.self_intersections.value, static_cast<double>(expected.pairs)) << rig.name;
  EXPECT_EQ(m.self_intersecting_faces, expected.faces) << rig.name;
  return expected.pairs;
}

// A coarser tube (16 rings x 12 segments, 410 faces) for the constructed cases: the brute
// force costs most on its many coplanar neighbours (the prism's columns, the cap fans), and
// the sanitizer build runs this file five times slower.
CylinderParams coarse_cylinder_params() {
  CylinderParams p;
  p.rings = 16;
  p.segments = 12;
  return p;
}

const Scene& coarse_cylinder() {
  static const Scene scene = make_cylinder_scene(coarse_cylinder_params());
  return scene;
}

// An axis-aligned box of 8 vertices and 12 outward triangles, appended to `mesh`. Each side
// is split along the diagonal from its (low u, low v) corner to its (high u, high v) corner,
// u and v being the next two axes after the side's normal axis (for the x sides: y then z, so
// the diagonal is where y and z are equally far along): the hand count of the rod test
// depends on it.
void add_box(Mesh& mesh, const Vec3& lo, const Vec3& hi) {
  const auto base = static_cast<std::uint32_t>(mesh.vertex_count());
  for (int c = 0; c < 8; ++c)
    mesh.positions.emplace_back((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                                (c & 4) ? hi.z() : lo.z());
  const Vec3 centre = 0.5 * (lo + hi);
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto corner = [&](int cu, int cv) {
        return base + static_cast<std::uint32_t>((side << axis) | (cu << u) | (cv << v));
      };
      const std::array<std::uint32_t, 4> q = {corner(0, 0), corner(1, 0), corner(1, 1),
                                              corner(0, 1)};
      Triangle t1{q[0], q[1], q[2]}, t2{q[0], q[2], q[3]};
      const Vec3& p0 = mesh.positions[q[0]];
      const Vec3 normal = (mesh.positions[q[1]] - p0).cross(mesh.positions[q[2]] - p0);
      if (normal.dot(p0 - centre) < 0.0) {
        std::swap(t1[1], t1[2]);
        std::swap(t2[1], t2[2]);
      }
      mesh.triangles.push_back(t1);
      mesh.triangles.push_back(t2);
    }
}

Mesh two_boxes(const Vec3& lo1, const Vec3& hi1, const Vec3& lo2, const Vec3& hi2) {
  Mesh mesh;
  add_box(mesh, lo1, hi1);
  add_box(mesh, lo2, hi2);
  return mesh;
}

// The brute force itself, on the smallest manifold meshes that exercise each sharing rule,
// with the answers by hand; the validator must agree on each.
TEST(SelfIntersectionCount, TwoAndThreeTriangleCasesMatchTheHandCount) {
  ValidatorOptions open;
  open.cap_open_meshes = false;  // the caps would add faces that are not counted anyway
  struct Case {
    const char* name;
    std::vector<Vec3> positions;
    std::vector<Triangle> triangles;
    std::size_t pairs;
  };
  const std::vector<Triangle> hinge = {{0, 1, 2}, {1, 0, 3}};
  // A fan of three triangles about vertex 0: the first and last share only vertex 0.
  const std::vector<Triangle> fan = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}};
  const Vec3 o(0, 0, 0), ex(1, 0, 0), ey(0, 1, 0);
  const std::vector<Case> cases = {
      // Shared edge, coplanar, the fourth vertex on the other side: a flat quad, no pair.
      {"flat hinge", {o, ex, ey, {0.5, -1.0, 0.0}}, hinge, 0},
      // Shared edge, coplanar, the fourth vertex on the same side: folded onto itself, 1 pair.
      {"hinge folded flat", {o, ex, ey, {0.5, 0.5, 0.0}}, hinge, 1},
      // Shared edge, almost folded but not coplanar: they meet only along the edge.
      {"hinge folded to 179 degrees", {o, ex, ey, {0.5, 0.5, 0.01}}, hinge, 0},
      // Shared vertex: the last face stands in the plane x = y and crosses the first face
      // (in z = 0) along a segment from vertex 0: 1 pair; the middle face shares an edge
      // with each and is not coplanar with either.
      {"fan crossing itself", {o, ex, ey, {0.3, 0.3, 1.0}, {0.3, 0.3, -1.0}}, fan, 1},
      // The same with the last face above z = 0: it meets the first only at vertex 0.
      {"fan touching at its apex", {o, ex, ey, {0.3, 0.3, 1.0}, {-0.5, 0.5, 1.0}}, fan, 0},
      // The last face's edge from vertex 0 lies in the first face: a segment, 1 pair.
      {"fan with an edge inside a face", {o, ex, ey, {0.3, 0.3, 1.0}, {0.3, 0.3, 0.0}}, fan, 1},
  };
  for (const Case& c : cases) {
    Mesh mesh;
    mesh.positions = c.positions;
    mesh.triangles = c.triangles;
    const Rig rig = ccm::testing::single_bone_rig(mesh, c.name);
    EXPECT_EQ(brute_force_self_intersections(mesh.triangles, mesh.positions).pairs, c.pairs)
        << c.name;
    EXPECT_EQ(expect_count_equals_brute_force(rig, Pose::identity(1), mesh.positions, open),
              c.pairs)
        << c.name;
  }
}

TEST(SelfIntersectionCount, RodThroughABoxMatchesTheHandCount) {
  // A unit box and a thin rod along x through it. The rod's cross-section (y in [0.6, 0.8],
  // z in [0.1, 0.3]) lies strictly inside the lower triangle (z < y) of each of the box's
  // x sides, and each of the rod's 4 long sides is 2 triangles that both span x from -1 to
  // 2, so both cross x = 0 and x = 1 inside that triangle: 8 rod triangles x 2 box
  // triangles = 16 pairs, 10 faces. Nothing else meets (the rod's ends are outside the box,
  // its long sides strictly inside the box's y and z sides).
  const Mesh mesh = two_boxes({0, 0, 0}, {1, 1, 1}, {-1.0, 0.6, 0.1}, {2.0, 0.8, 0.3});
  const Rig rig = ccm::testing::single_bone_rig(mesh, "rod-through-box");
  EXPECT_EQ(expect_count_equals_brute_force(rig, Pose::identity(1), mesh.positions), 16u);
  const FrameValidator validator(rig);
  const FrameMetrics m = validator.measure(Pose::identity(1), mesh.positions);
  // The box's lower triangles of its x sides (its faces 0 and 2, from add_box's order) and
  // the rod's 4 long sides (its faces 4 to 11, i.e. 16 to 23 of the mesh).
  const std::vector<std::uint32_t> faces = {0, 2, 16, 17, 18, 19, 20, 21, 22, 23};
  EXPECT_EQ(m.self_intersecting_faces, faces);
}

TEST(SelfIntersectionCount, OverlappingBoxesEqualTheBruteForce) {
  // Corner overlap at half a side: the intersection curves run through the sides' diagonal
  // ends and corners exactly, where only exact predicates agree.
  const Mesh corner = two_boxes({0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}, {1.5, 1.5, 1.5});
  // A general corner overlap.
  const Mesh general = two_boxes({0, 0, 0}, {1, 1, 1}, {0.3, 0.45, 0.62}, {1.4, 1.7, 1.3});
  // A box resting on another's side: coplanar contact, which CGAL counts as intersecting.
  const Mesh resting = two_boxes({0, 0, 0}, {1, 1, 1}, {1.0, 0.25, 0.25}, {2.0, 0.75, 0.75});
  // One box's edge poking through another's side.
  Mesh poking;
  add_box(poking, {0, 0, 0}, {1, 1, 1});
  Mesh tilted;
  add_box(tilted, {-0.3, -0.3, -0.3}, {0.3, 0.3, 0.3});
  const Affine turn = Eigen::Translation3d(1.2, 0.5, 0.45) *
                      Eigen::AngleAxisd(M_PI / 4.0, Vec3::UnitZ()) *
                      Eigen::AngleAxisd(0.3, Vec3::UnitX());
  const auto offset = static_cast<std::uint32_t>(poking.vertex_count());
  for (const Vec3& p : tilted.positions) poking.positions.push_back(turn * p);
  for (const Triangle& t : tilted.triangles)
    poking.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});

  const std::pair<const char*, const Mesh*> meshes[] = {{"corner-overlap", &corner},
                                                        {"general-overlap", &general},
                                                        {"resting", &resting},
                                                        {"edge-poking", &poking}};
  for (const auto& [name, mesh] : meshes) {
    const Rig rig = ccm::testing::single_bone_rig(*mesh, name);
    const std::size_t count =
        expect_count_equals_brute_force(rig, Pose::identity(1), mesh->positions);
    EXPECT_GT(count, 0u) << name;
    RecordProperty(name, static_cast<int>(count));
  }
}

TEST(SelfIntersectionCount, CrossingTubesEqualTheBruteForce) {
  // test_self_intersections.cpp's two tubes crossing at right angles (coarser), counted
  // exactly.
  const Mesh& tube = coarse_cylinder().rig.bind_mesh;
  const Mesh crossing = ccm::testing::crossing_tubes(tube);
  const Rig rig = ccm::testing::single_bone_rig(crossing, "crossing-tubes");
  const std::size_t count =
      expect_count_equals_brute_force(rig, Pose::identity(1), crossing.positions);
  EXPECT_GT(count, 0u);
  RecordProperty("pairs", static_cast<int>(count));
}

TEST(SelfIntersectionCount, LbsInnerElbowAt150DegreesEqualsTheBruteForce) {
  // The real use case: LBS folds the inner elbow into itself; every pair there is counted.
  const Rig& rig = ccm::testing::small_cylinder().rig;
  const LinearBlendSkinning lbs(rig);
  const Pose pose = ccm::testing::bend_pose(rig, 150.0);
  const std::vector<Vec3> frame = ccm::testing::deformed(lbs, rig, pose);
  const std::size_t count = expect_count_equals_brute_force(rig, pose, frame);
  EXPECT_GT(count, 0u);
  RecordProperty("pairs", static_cast<int>(count));
  // The bind pose has none, by either count (adjacent faces of a convex tube never count).
  EXPECT_EQ(expect_count_equals_brute_force(rig, Pose::identity(2), rig.bind_mesh.positions), 0u);
}

TEST(SelfIntersectionCount, VertexOrFacePushedThroughTheOppositeWallEqualsTheBruteForce) {
  // A vertex, then a face (its three vertices by one translation), of the middle ring moved
  // straight across the tube to 0.5 radii beyond the far wall: the faces around them are
  // stretched into spikes that pierce the far wall (the moved face itself ends up outside).
  const Rig& rig = coarse_cylinder().rig;
  const CylinderParams p = coarse_cylinder_params();
  const auto ring = static_cast<std::uint32_t>(p.rings / 2);
  const auto segments = static_cast<std::uint32_t>(p.segments);
  // The generator's first triangle of the quad at (ring, segment 0).
  const Triangle face = rig.bind_mesh.triangles[2 * ring * segments];
  ASSERT_EQ(face[0], ring * segments);
  const std::vector<std::vector<std::uint32_t>> pushed = {{ring * segments},
                                                          {face[0], face[1], face[2]}};
  for (const std::vector<std::uint32_t>& moved : pushed) {
    std::vector<Vec3> frame = rig.bind_mesh.positions;
    Vec3 centre = Vec3::Zero();
    for (const std::uint32_t v : moved) centre += frame[v] / static_cast<double>(moved.size());
    const Vec3 across = -2.5 * Vec3(0.0, centre.y(), centre.z());
    for (const std::uint32_t v : moved) frame[v] += across;
    const std::size_t count = expect_count_equals_brute_force(rig, Pose::identity(2), frame);
    EXPECT_GT(count, 0u) << moved.size() << " vertices moved";
    RecordProperty(moved.size() == 1 ? "vertex_pairs" : "face_pairs", static_cast<int>(count));
  }
}

// CGAL's PMP::self_intersections on the frame as it is, sequentially: the pairs as triangle
// indices (the test meshes are manifold: face k is triangle k).
std::set<std::pair<std::uint32_t, std::uint32_t>> cgal_pairs(const Mesh& mesh,
                                                             std::span<const Vec3> frame) {
  using Inexact = CGAL::Exact_predicates_inexact_constructions_kernel;
  using SurfaceMesh = CGAL::Surface_mesh<Inexact::Point_3>;
  SurfaceMesh m;
  for (const Vec3& p : frame) m.add_vertex(Inexact::Point_3(p.x(), p.y(), p.z()));
  for (const Triangle& t : mesh.triangles)
    EXPECT_NE(m.add_face(SurfaceMesh::Vertex_index(t[0]), SurfaceMesh::Vertex_index(t[1]),
                         SurfaceMesh::Vertex_index(t[2])),
              SurfaceMesh::null_face());
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections<CGAL::Sequential_tag>(
      m, std::back_inserter(pairs));
  std::set<std::pair<std::uint32_t, std::uint32_t>> out;
  for (const auto& [a, b] : pairs) {
    EXPECT_NE(a, b) << "the sweeps here have no degenerate face";
    out.insert(
        std::minmax(static_cast<std::uint32_t>(a.idx()), static_cast<std::uint32_t>(b.idx())));
  }
  EXPECT_EQ(out.size(), pairs.size()) << "CGAL reports each pair once";
  return out;
}

// The faces in any of `pairs`, ascending and unique (the validator's face list).
std::vector<std::uint32_t> faces_in(
    const std::set<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  std::vector<std::uint32_t> faces;
  for (const auto& [f, g] : pairs) faces.insert(faces.end(), {f, g});
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  return faces;
}

// A one-bone rig around `mesh` measured as it is, without the Hausdorff distance.
FrameMetrics measure_as_it_is(const Mesh& mesh, const std::string& name) {
  const Rig rig = ccm::testing::single_bone_rig(mesh, name);
  ValidatorOptions options;
  options.compute_hausdorff = false;
  return FrameValidator(rig, options).measure(Pose::identity(1), mesh.positions);
}

// Every frame of the sweep, by every method: the validator's count and faces equal CGAL's.
// Returns the total of pairs, so a caller can insist the sweep intersects somewhere.
std::size_t expect_sweep_equals_cgal(const Scene& scene, const std::string& animation,
                                     const std::vector<const Deformer*>& methods) {
  ValidatorOptions options;
  options.compute_hausdorff = false;
  const FrameValidator validator(scene.rig, options);
  const Animation* a = scene.find_animation(animation);
  EXPECT_NE(a, nullptr) << animation;
  if (!a) return 0;
  std::size_t total = 0;
  for (const Deformer* method : methods)
    for (const Frame& frame : a->frames) {
      const std::vector<Vec3> positions = ccm::testing::deformed(*method, scene.rig, frame.pose);
      const FrameMetrics m = validator.measure(frame.pose, positions);
      const auto expected = cgal_pairs(scene.rig.bind_mesh, positions);
      const std::vector<std::uint32_t> faces = faces_in(expected);
      EXPECT_TRUE(m.self_intersections.defined()) << m.self_intersections.reason;
      if (!m.self_intersections.defined()) continue;
      EXPECT_EQ(*m.self_intersections.value, static_cast<double>(expected.size()))
          << scene.name << " " << animation << " at " << frame.angle_deg;
      EXPECT_EQ(m.self_intersecting_faces, faces)
          << scene.name << " " << animation << " at " << frame.angle_deg;
      total += expected.size();
    }
  return total;
}

TEST(SelfIntersectionCount, CylinderBendSweepEqualsCgalsOwnCount) {
  // The default cylinder (64 x 48), every 10 degrees to 150: LBS and DQS overlap at the inner
  // elbow from about 60 degrees, so the sweep holds both empty and crowded frames.
  const Scene& scene = ccm::testing::default_cylinder();
  const LinearBlendSkinning lbs(scene.rig);
  const DualQuaternionSkinning dqs(scene.rig);
  const std::size_t total = expect_sweep_equals_cgal(scene, "bend", {&lbs, &dqs});
  EXPECT_GT(total, 0u);
  RecordProperty("pairs", static_cast<int>(total));
}

TEST(SelfIntersectionCount, ArmSweepsEqualCgalsOwnCount) {
  // The arm: tapered, elliptic, a biceps bump (no cylinder's flat directions), bent and
  // twisted; a coarser arm than the default keeps the test quick.
  ArmParams params;
  params.rings = 48;
  params.segments = 24;
  params.bend_step_deg = 30.0;
  params.twist_step_deg = 45.0;
  const Scene scene = make_arm_scene(params);
  const LinearBlendSkinning lbs(scene.rig);
  const DualQuaternionSkinning dqs(scene.rig);
  EXPECT_GT(expect_sweep_equals_cgal(scene, "bend", {&lbs, &dqs}), 0u);
  expect_sweep_equals_cgal(scene, "twist", {&lbs, &dqs});
}

TEST(SelfIntersectionCount, CrossingTubesEqualCgalsOwnCount) {
  // Two tubes through each other at right angles: pairs of faces that share no vertex.
  const Mesh& tube = coarse_cylinder().rig.bind_mesh;
  const Mesh crossing = ccm::testing::crossing_tubes(tube);
  const FrameMetrics m = measure_as_it_is(crossing, "crossing-tubes");
  const auto expected = cgal_pairs(crossing, crossing.positions);
  EXPECT_GT(expected.size(), 0u);
  ASSERT_TRUE(m.self_intersections.defined());
  EXPECT_EQ(*m.self_intersections.value, static_cast<double>(expected.size()));
}

// Faces far larger than the mesh's own (two thin slabs, 12 triangles each, across the fine
// default tube and across each other): the box-pair grid keeps such faces out of its cells
// and tests them from the cells they cover, and against each other. Count and faces equal
// CGAL's own; the slabs' faces meet the tube's and the other slab's.
TEST(SelfIntersectionCount, LargeFacesAcrossAFineTubeEqualCgalsOwnCount) {
  Mesh mesh = ccm::testing::default_cylinder().rig.bind_mesh;
  add_box(mesh, Vec3(1.9, -2.0, -2.0), Vec3(2.1, 2.0, 2.0));
  add_box(mesh, Vec3(-1.0, -0.05, -1.5), Vec3(5.0, 0.05, 1.5));
  const FrameMetrics m = measure_as_it_is(mesh, "slabs-across-a-tube");
  const auto expected = cgal_pairs(mesh, mesh.positions);
  const auto tube_faces = static_cast<std::uint32_t>(mesh.triangle_count() - 24);
  std::size_t slab_with_slab = 0;
  for (const auto& [f, g] : expected) slab_with_slab += f >= tube_faces && g >= tube_faces;
  EXPECT_GT(slab_with_slab, 0u);
  EXPECT_GT(expected.size(), slab_with_slab);
  ASSERT_TRUE(m.self_intersections.defined()) << m.self_intersections.reason;
  EXPECT_EQ(*m.self_intersections.value, static_cast<double>(expected.size()));
  EXPECT_EQ(m.self_intersecting_faces, faces_in(expected));
}

}  // namespace
}  // namespace ccm::validators
