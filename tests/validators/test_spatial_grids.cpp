// The validators' two grids against brute force, on inputs built to reach every path: a fine
// strip of small triangles with a few faces far larger than the rest (kept out of the cells
// and tested on their own), queries inside and far outside the grid, starting bounds loose
// and tight, and boxes that only touch (closed boxes: touching counts).
//   FaceGrid::nearest must return the least distance over every face, and of equally near
//   faces the lowest index (the distance uses the same function, so equality is exact).
//   overlapping_box_pairs must return each intersecting pair once, and no other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "face_grid.hpp"
#include "overlapping_boxes.hpp"
#include "point_triangle_distance.hpp"

namespace ccm::validators::detail {
namespace {

struct Soup {
  std::vector<Vec3> points;
  std::vector<Triangle> faces;
};

// A 40 x 40 wavy strip of small triangles, and three large triangles across it.
Soup strip_with_large_faces() {
  Soup s;
  const int n = 40;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      s.points.emplace_back(0.05 * i, 0.05 * j, 0.02 * std::sin(0.7 * i) * std::cos(0.5 * j));
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      s.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  const auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const auto k = static_cast<std::uint32_t>(s.points.size());
    s.points.insert(s.points.end(), {a, b, c});
    s.faces.push_back({k, k + 1, k + 2});
  };
  add({-0.5, -0.5, 0.3}, {2.5, 0.0, 0.3}, {0.0, 2.5, 0.3});   // a roof over the strip
  add({1.0, -0.5, -1.0}, {1.0, 2.5, -1.0}, {1.0, 1.0, 1.0});  // a wall through it
  add({-0.5, 1.0, -0.2}, {2.5, 1.0, -0.2}, {1.0, 1.0, 0.2});  // another, crossing the wall
  return s;
}

TEST(SpatialGrids, NearestFaceEqualsTheBruteForceFromAnyStartingBound) {
  const Soup s = strip_with_large_faces();
  const FaceGrid grid(s.faces, s.points);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-1.0, 3.0);
  for (int q = 0; q < 400; ++q) {
    const Vec3 p(coordinate(random), coordinate(random), 0.5 * coordinate(random) - 0.5);
    NearestFace expected{std::numeric_limits<double>::infinity(), 0};
    for (std::uint32_t f = 0; f < s.faces.size(); ++f) {
      const Triangle& t = s.faces[f];
      const double d = distance_to_triangle(p, s.points[t[0]], s.points[t[1]], s.points[t[2]]);
      if (d < expected.distance) expected = {d, f};
    }
    // From no bound, from a face's own distance (a loose or tight bound) and from the answer.
    const auto start_face = static_cast<std::uint32_t>(q % s.faces.size());
    for (const NearestFace start :
         {NearestFace{std::numeric_limits<double>::infinity(), 0},
          NearestFace{grid.distance_to_face(p, start_face), start_face}, expected}) {
      const NearestFace got = grid.nearest(p, start);
      EXPECT_EQ(got.distance, expected.distance) << "query " << q;
      EXPECT_EQ(got.face, expected.face) << "query " << q;
    }
  }
}

TEST(SpatialGrids, OverlappingBoxPairsEqualTheBruteForce) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> corner(0.0, 10.0), small(0.0, 0.3), large(6.0, 9.0);
  std::vector<AxisBox> boxes;
  for (int i = 0; i < 600; ++i) {
    const bool is_large = i % 50 == 0;
    // The large ones share a layer in z, so that some meet each other as well.
    const Vec3 low(corner(random), corner(random), is_large ? 5.0 : corner(random));
    const Vec3 size = is_large ? Vec3(large(random), large(random), small(random))
                               : Vec3(small(random), small(random), small(random));
    boxes.push_back({low, low + size});
  }
  // Boxes that only touch another: a shared face, a shared corner.
  boxes.push_back({boxes[1].high, boxes[1].high + Vec3::Constant(0.2)});
  boxes.push_back({Vec3(boxes[2].high.x(), boxes[2].low.y(), boxes[2].low.z()),
                   Vec3(boxes[2].high.x() + 0.2, boxes[2].high.y(), boxes[2].high.z())});
  std::set<std::pair<std::uint32_t, std::uint32_t>> expected;
  for (std::uint32_t i = 0; i < boxes.size(); ++i)
    for (std::uint32_t j = i + 1; j < boxes.size(); ++j) {
      const AxisBox &a = boxes[i], &b = boxes[j];
      if ((a.low.array() <= b.high.array()).all() && (b.low.array() <= a.high.array()).all())
        expected.emplace(i, j);
    }
  const auto got = overlapping_box_pairs(boxes);
  const std::set<std::pair<std::uint32_t, std::uint32_t>> unique(got.begin(), got.end());
  EXPECT_EQ(unique.size(), got.size()) << "a pair reported twice";
  EXPECT_EQ(unique, expected);
  EXPECT_TRUE(expected.count({1u, static_cast<std::uint32_t>(boxes.size() - 2)}));
  EXPECT_TRUE(expected.count({2u, static_cast<std::uint32_t>(boxes.size() - 1)}));
  for (const auto& [i, j] : got) EXPECT_LT(i, j);
  std::size_t large_with_large = 0;
  for (const auto& [i, j] : expected) large_with_large += i % 50 == 0 && j % 50 == 0 && j < 600;
  EXPECT_GT(large_with_large, 0u);
}

}  // namespace
}  // namespace ccm::validators::detail
