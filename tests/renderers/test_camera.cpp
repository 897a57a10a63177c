#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/camera.hpp>
#include <vector>

namespace ccm::render {
namespace {

TEST(Camera, ViewNamesRoundTripAndUnknownNamesAreRejected) {
  for (View v : {View::kSide, View::kFront, View::kTop, View::kThreeQuarter})
    EXPECT_EQ(parse_view(view_name(v)), v);
  try {
    parse_view("sideways");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sideways"), std::string::npos);
  }
}

TEST(Camera, SideViewLooksAcrossTheBendPlaneWithXToTheRight) {
  const Eigen::AlignedBox3d box(Vec3(-2, -0.5, -0.5), Vec3(2, 0.5, 0.5));
  const Camera camera = frame_camera(View::kSide, box, 200, 100, true, 0.0);
  EXPECT_TRUE(camera.forward.isApprox(Vec3(0, 0, -1)));
  EXPECT_TRUE(camera.right.isApprox(Vec3(1, 0, 0)));
  // The wide box fills the width exactly: x = +-2 projects to the image's outer edges.
  const auto left = camera.project(Vec3(-2, 0, 0)), right = camera.project(Vec3(2, 0, 0));
  ASSERT_TRUE(left && right);
  EXPECT_NEAR((*left)[0], -0.5, 1e-9);
  EXPECT_NEAR((*right)[0], 199.5, 1e-9);
  const auto top = camera.project(Vec3(0, 0.5, 0));
  EXPECT_NEAR((*top)[1], 24.5, 1e-9);  // 2 units over 100 px: 0.5 up is 25 px above the middle
}

TEST(Camera, ProjectInvertsPrimaryRays) {
  const Eigen::AlignedBox3d box(Vec3(-1, -1, -1), Vec3(1, 2, 1));
  for (View v : {View::kSide, View::kFront, View::kTop, View::kThreeQuarter})
    for (bool ortho : {true, false}) {
      const Camera camera = frame_camera(v, box, 64, 48, ortho);
      Vec3 origin, direction;
      camera.primary_ray(10, 37, origin, direction);
      const auto pixel = camera.project(origin + 3.0 * direction);
      ASSERT_TRUE(pixel.has_value());
      EXPECT_NEAR((*pixel)[0], 10, 1e-9);
      EXPECT_NEAR((*pixel)[1], 37, 1e-9);
    }
}

TEST(Camera, PerspectiveFramingKeepsTheBoxInView) {
  const Eigen::AlignedBox3d box(Vec3(-2, -0.5, -0.5), Vec3(2, 1.5, 0.5));
  for (View v : {View::kSide, View::kFront, View::kTop, View::kThreeQuarter}) {
    const Camera camera = frame_camera(v, box, 120, 90, false);
    for (int c = 0; c < 8; ++c) {
      const auto p = camera.project(box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      ASSERT_TRUE(p.has_value());
      EXPECT_GE((*p)[0], -0.5 - 1e-6) << view_name(v);
      EXPECT_LE((*p)[0], 119.5 + 1e-6) << view_name(v);
      EXPECT_GE((*p)[1], -0.5 - 1e-6) << view_name(v);
      EXPECT_LE((*p)[1], 89.5 + 1e-6) << view_name(v);
    }
  }
}

TEST(Camera, SequenceBoundsCoverEveryFrame) {
  Eigen::AlignedBox3d box;
  const std::vector<Vec3> first = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  const std::vector<Vec3> second = {Vec3(0.5, 2, -1)};
  extend_bounds(box, first);
  extend_bounds(box, second);
  EXPECT_TRUE(box.min().isApprox(Vec3(0, 0, -1)));
  EXPECT_TRUE(box.max().isApprox(Vec3(1, 2, 0)));
}

TEST(Camera, BadFramingInputIsRejected) {
  EXPECT_THROW(frame_camera(View::kSide, Eigen::AlignedBox3d(), 10, 10, true), ccm::LogicError);
  const Eigen::AlignedBox3d box(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  EXPECT_THROW(frame_camera(View::kSide, box, 0, 10, true), ccm::LogicError);
}

TEST(FittedImageSize, TakesTheAspectOfTheBoxWithinTheMaximum) {
  Eigen::AlignedBox3d box(Vec3(-4, -1, -1), Vec3(4, 1, 1));  // 8 x 2 seen from the side
  const ImageSize wide = fitted_image_size(View::kSide, box, 512, 512);
  EXPECT_EQ(wide.width, 512);
  EXPECT_EQ(wide.height, 128);
  box = Eigen::AlignedBox3d(Vec3(-1, -2, -1), Vec3(1, 2, 1));
  const ImageSize tall = fitted_image_size(View::kSide, box, 400, 300);
  EXPECT_EQ(tall.height, 300);
  EXPECT_EQ(tall.width, 150);
  box = Eigen::AlignedBox3d(Vec3(-10, -0.01, -1), Vec3(10, 0.01, 1));  // edge-on: a quarter
  EXPECT_EQ(fitted_image_size(View::kSide, box, 512, 512).height, 128);
  EXPECT_THROW(fitted_image_size(View::kSide, Eigen::AlignedBox3d(), 64, 64), ccm::LogicError);
  EXPECT_THROW(fitted_image_size(View::kSide, box, 0, 64), ccm::LogicError);
}

}  // namespace
}  // namespace ccm::render
