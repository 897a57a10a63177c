#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <ccm/core/errors.hpp>
#include <ccm/deform/lbs.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <cmath>

#include "test_meshes.hpp"

namespace ccm::render {
namespace {

using testing::bounds_of;
using testing::unit_sphere;

TEST(MeshRenderer, UnitSphereCoversAQuarterPiOfAnImageSpanningItsDiameter) {
  const Mesh sphere = unit_sphere();
  MeshRenderer renderer(sphere, "unit sphere");
  for (View view : {View::kSide, View::kTop, View::kFront}) {
    const Camera camera = frame_camera(view, bounds_of(sphere), 256, 256, true, 0.0);
    EXPECT_NEAR(camera.half_height, 1.0, 1e-12);
    const auto ids = renderer.face_ids(camera, 256, 256);
    std::size_t covered = 0;
    for (std::int64_t id : ids) covered += id >= 0 ? 1 : 0;
    const double fraction = static_cast<double>(covered) / static_cast<double>(ids.size());
    EXPECT_NEAR(fraction / (M_PI / 4), 1.0, 0.01) << view_name(view);

    // The shaded image agrees: exactly the covered pixels differ from the background.
    RenderOptions options;
    options.width = options.height = 256;
    const Image image = renderer.render(camera, options);
    std::size_t shaded = 0;
    for (int y = 0; y < 256; ++y)
      for (int x = 0; x < 256; ++x) shaded += image.at(x, y) != options.background ? 1 : 0;
    EXPECT_EQ(shaded, covered) << view_name(view);
  }
}

TEST(MeshRenderer, RayAimedAtTheCentreHitsAtDistanceOneFromTwo) {
  MeshRenderer renderer(unit_sphere(), "unit sphere");
  for (const Vec3& eye : {Vec3(0, 0, 2), Vec3(2, 0, 0), Vec3(0, -2, 0)}) {
    const auto hit = renderer.intersect(eye, -eye.normalized());
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->distance, 1.0, 1e-5);
  }
  // The same through a perspective camera's centre pixel (odd size: a pixel on the axis).
  const Camera camera =
      look_at(Vec3(0, 0, 2), Vec3::Zero(), Vec3::UnitY(), 65, 65, false, std::tan(0.5));
  Vec3 origin, direction;
  camera.primary_ray(32, 32, origin, direction);
  const auto hit = renderer.intersect(origin, direction);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 1.0, 1e-5);
  EXPECT_FALSE(renderer.intersect(Vec3(0, 0, 2), Vec3(0, 0, 1)).has_value());
}

Mesh bent_cylinder(const Scene& scene, double angle_deg) {
  const Animation& bend = scene.animations.front();
  const Frame* frame = &bend.frames.front();
  for (const Frame& f : bend.frames)
    if (std::abs(f.angle_deg - angle_deg) < 1e-9) frame = &f;
  Mesh mesh = scene.rig.bind_mesh;
  LinearBlendSkinning lbs(scene.rig);
  lbs.deform(frame->pose, mesh.positions);
  return mesh;
}

RenderOptions all_features(int size) {
  RenderOptions options;
  options.width = options.height = size;
  options.ambient_occlusion = true;
  options.edges = true;
  return options;
}

TEST(MeshRenderer, RefitAfterMovingVerticesEqualsAFreshBuild) {
  CylinderParams params;
  params.rings = 16;
  params.segments = 12;
  const Scene scene = make_cylinder_scene(params);
  const Mesh bent = bent_cylinder(scene, 60.0);
  ASSERT_NE(bent.positions, scene.rig.bind_mesh.positions);

  MeshRenderer refitted(scene.rig.bind_mesh, "cylinder");
  refitted.update(bent.positions);
  MeshRenderer fresh(bent, "bent cylinder");
  EXPECT_TRUE(refitted.bounds().isApprox(fresh.bounds()));

  const Camera camera = frame_camera(View::kSide, fresh.bounds(), 96, 96, false);
  RenderOptions options = all_features(96);
  // By default the AO radius follows the first (bind) pose; name it so both renderers agree.
  options.ao_radius = 0.4;
  const Image a = refitted.render(camera, options);
  const Image b = fresh.render(camera, options);
  // (60 degrees: the 16 x 12 tube does not self-intersect yet, so no two distant faces meet.)
  // A ray through an edge shared by two faces hits both at the same distance, and which one
  // Embree reports depends on the BVH's traversal order, which differs between a refitted and
  // a fresh tree. So the two must agree everywhere except on such ties: every pixel whose face
  // differs must see two faces that share a vertex, and such pixels must be rare.
  const auto ids_refitted = refitted.face_ids(camera, 96, 96);
  const auto ids_fresh = fresh.face_ids(camera, 96, 96);
  ASSERT_EQ(ids_refitted.size(), ids_fresh.size());
  std::size_t tied = 0;
  for (std::size_t i = 0; i < ids_fresh.size(); ++i) {
    if (ids_refitted[i] == ids_fresh[i]) continue;
    ASSERT_GE(ids_refitted[i], 0) << "pixel " << i << ": hit in one tree, missed in the other";
    ASSERT_GE(ids_fresh[i], 0) << "pixel " << i << ": hit in one tree, missed in the other";
    const Triangle& f = bent.triangles[static_cast<std::size_t>(ids_refitted[i])];
    const Triangle& g = bent.triangles[static_cast<std::size_t>(ids_fresh[i])];
    bool share = false;
    for (const auto v : f)
      for (const auto w : g) share = share || v == w;
    EXPECT_TRUE(share) << "pixel " << i << ": faces " << ids_refitted[i] << " and " << ids_fresh[i]
                       << " are not neighbours";
    ++tied;
  }
  EXPECT_LE(tied, ids_fresh.size() / 200) << "too many edge ties";
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    if (a.pixels[i] != b.pixels[i]) ++differing;
  // Each tied pixel may shade differently (another face normal), and so may the pixels whose
  // occlusion rays graze the same edges; nothing else.
  EXPECT_LE(differing, 3 * (tied + ids_fresh.size() / 500)) << "tied pixels " << tied;
  // And it really moved: the bind pose looks different from the same camera.
  MeshRenderer bind(scene.rig.bind_mesh, "cylinder");
  EXPECT_NE(bind.render(camera, all_features(96)).pixels, a.pixels);
}

TEST(MeshRenderer, ImagesAreBitIdenticalWithOneAndTwoThreads) {
  CylinderParams params;
  params.rings = 16;
  params.segments = 12;
  const Scene scene = make_cylinder_scene(params);
  const Mesh bent = bent_cylinder(scene, 120.0);
  Overlay overlay;
  overlay.highlighted_faces = {3, 40};
  for (std::size_t v = 0; v < bent.vertex_count(); ++v)
    overlay.vertex_scalar.push_back(bent.positions[v].y());
  overlay.scalar_min = -1.0;
  overlay.scalar_max = 1.5;
  overlay.colormap = "turbo";
  const auto render_with_threads = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    MeshRenderer renderer(scene.rig.bind_mesh, "cylinder");
    renderer.update(bent.positions);
    // Sizes that are not multiples of the tile or packet width.
    const Camera camera = frame_camera(View::kThreeQuarter, renderer.bounds(), 77, 61, false);
    RenderOptions options = all_features(77);
    options.height = 61;
    return renderer.render(camera, options, overlay);
  };
  const Image one = render_with_threads(1);
  const Image two = render_with_threads(2);
  EXPECT_EQ(one.pixels, two.pixels);
}

TEST(MeshRenderer, PaintedFaceAppearsInTheSignalColourWhereItProjects) {
  const Mesh sphere = unit_sphere(24, 48);
  MeshRenderer renderer(sphere, "unit sphere");
  const Camera camera = frame_camera(View::kSide, bounds_of(sphere), 128, 128, true);
  RenderOptions options;
  options.width = options.height = 128;
  // A face on the visible (+z) side, near but not at the centre of the view.
  std::uint32_t painted = 0;
  double best = 1e9;
  for (std::uint32_t f = 0; f < sphere.triangle_count(); ++f) {
    const auto& t = sphere.triangles[f];
    const Vec3 c = (sphere.positions[t[0]] + sphere.positions[t[1]] + sphere.positions[t[2]]) / 3;
    const double score = (c - Vec3(0.35, 0.25, 0.9).normalized()).norm();
    if (score < best) best = score, painted = f;
  }
  const auto& t = sphere.triangles[painted];
  const Vec3 centroid =
      (sphere.positions[t[0]] + sphere.positions[t[1]] + sphere.positions[t[2]]) / 3;
  const auto pixel = camera.project(centroid);
  ASSERT_TRUE(pixel.has_value());
  const int px = static_cast<int>(std::lround((*pixel)[0]));
  const int py = static_cast<int>(std::lround((*pixel)[1]));

  const Image plain = renderer.render(camera, options);
  Overlay overlay;
  overlay.highlighted_faces = {painted};
  const Image marked = renderer.render(camera, options, overlay);
  EXPECT_EQ(marked.at(px, py), options.signal);
  EXPECT_NE(plain.at(px, py), options.signal);
  // Only that face's pixels changed, and they are few.
  std::size_t changed = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x)
      if (marked.at(x, y) != plain.at(x, y)) {
        ++changed;
        EXPECT_EQ(marked.at(x, y), options.signal);
      }
  EXPECT_GT(changed, 0u);
  EXPECT_LT(changed, 200u);
}

TEST(MeshRenderer, PacketsSeeWhatSingleRaysSee) {
  CylinderParams params;
  params.rings = 16;
  params.segments = 12;
  const Scene scene = make_cylinder_scene(params);
  MeshRenderer renderer(scene.rig.bind_mesh, "cylinder");
  renderer.update(bent_cylinder(scene, 60.0).positions);
  for (bool orthographic : {true, false}) {
    const Camera camera =
        frame_camera(View::kThreeQuarter, renderer.bounds(), 45, 37, orthographic);
    const auto ids = renderer.face_ids(camera, 45, 37);
    std::size_t hits = 0;
    for (int y = 0; y < 37; ++y)
      for (int x = 0; x < 45; ++x) {
        Vec3 origin, direction;
        camera.primary_ray(x, y, origin, direction);
        const auto hit = renderer.intersect(origin, direction);
        const std::int64_t expected = hit ? static_cast<std::int64_t>(hit->face) : -1;
        EXPECT_EQ(ids[y * 45 + x], expected) << x << ", " << y;
        hits += hit ? 1 : 0;
      }
    EXPECT_GT(hits, 45u * 37u / 10u);
  }
}

int pixels_darkened(const Image& with, const Image& without) {
  int n = 0;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x) n += with.at(x, y)[1] < without.at(x, y)[1] ? 1 : 0;
  return n;
}

TEST(MeshRenderer, EdgesShowOnLargeTrianglesAndFadeOnTinyOnes) {
  RenderOptions plain;
  plain.width = plain.height = 96;
  RenderOptions edged = plain;
  edged.edges = true;
  const Mesh coarse = unit_sphere(8, 12), fine = unit_sphere(100, 200);
  MeshRenderer coarse_renderer(coarse, "coarse sphere"), fine_renderer(fine, "fine sphere");
  const Camera camera = frame_camera(View::kSide, bounds_of(coarse), 96, 96, true);
  const int coarse_lines =
      pixels_darkened(coarse_renderer.render(camera, edged), coarse_renderer.render(camera, plain));
  EXPECT_GT(coarse_lines, 200);   // a visible wireframe
  EXPECT_LT(coarse_lines, 3000);  // but not the whole disc (about 7200 pixels)
  // Triangles under a pixel across: no lines rather than a black disc.
  EXPECT_EQ(
      pixels_darkened(fine_renderer.render(camera, edged), fine_renderer.render(camera, plain)), 0);
}

TEST(MeshRenderer, RenderingAtAnotherSizeKeepsTheFraming) {
  const Mesh sphere = unit_sphere(16, 32);
  MeshRenderer renderer(sphere, "unit sphere");
  const Camera camera = frame_camera(View::kSide, bounds_of(sphere), 256, 256, true, 0.0);
  const auto ids = renderer.face_ids(camera, 64, 64);
  // Spans the diameter at 64 px too: the middle row is covered edge to edge, corners empty.
  EXPECT_GE(ids[32 * 64 + 0], 0);
  EXPECT_GE(ids[32 * 64 + 63], 0);
  EXPECT_EQ(ids[0], -1);
  EXPECT_EQ(ids[64 * 64 - 1], -1);
}

TEST(MeshRenderer, HeatMapWithAMissingFontFailsBeforeRendering) {
  const Mesh sphere = unit_sphere(8, 8);
  MeshRenderer renderer(sphere, "unit sphere");
  RenderOptions options;
  options.width = options.height = 32;
  options.font = "/no/fonts/here.ttf";
  Overlay overlay;
  overlay.vertex_scalar.assign(sphere.vertex_count(), 0.5);
  const Camera camera = frame_camera(View::kSide, bounds_of(sphere), 32, 32, true);
  EXPECT_THROW(renderer.render(camera, options, overlay), InputError);
  options.colour_bar = false;  // without a legend no text is drawn, so no font is needed
  EXPECT_NO_THROW(renderer.render(camera, options, overlay));
}

TEST(MeshRenderer, HeatMapFollowsTheScalar) {
  const Mesh sphere = unit_sphere(16, 32);
  MeshRenderer renderer(sphere, "unit sphere");
  const Camera camera = frame_camera(View::kSide, bounds_of(sphere), 64, 64, true);
  RenderOptions options;
  options.width = options.height = 64;
  options.colour_bar = false;
  Overlay overlay;
  for (const Vec3& p : sphere.positions) overlay.vertex_scalar.push_back(p.x());
  overlay.scalar_min = -1;
  overlay.scalar_max = 1;
  const Image image = renderer.render(camera, options, overlay);
  // Viridis runs from dark purple to bright yellow: the +x side is greener/yellower.
  const Rgb left = image.at(14, 32), right = image.at(50, 32);
  EXPECT_GT(right[1], left[1]);
  EXPECT_GT(left[2], left[0]);
}

TEST(MeshRenderer, BadInputGivesClearErrors) {
  const Mesh sphere = unit_sphere(8, 8);
  MeshRenderer renderer(sphere, "unit sphere");
  const Camera camera = frame_camera(View::kSide, bounds_of(sphere), 32, 32, true);
  RenderOptions zero;
  zero.width = 0;
  EXPECT_THROW(renderer.render(camera, zero), ccm::LogicError);
  EXPECT_THROW(renderer.face_ids(camera, 32, 0), ccm::LogicError);
  RenderOptions small;
  small.width = small.height = 32;
  Overlay wrong_face;
  wrong_face.highlighted_faces = {static_cast<std::uint32_t>(sphere.triangle_count())};
  EXPECT_THROW(renderer.render(camera, small, wrong_face), InputError);
  Overlay wrong_count;
  wrong_count.vertex_scalar = {1.0, 2.0};
  EXPECT_THROW(renderer.render(camera, small, wrong_count), InputError);
  std::vector<Vec3> moved = sphere.positions;
  moved.pop_back();
  EXPECT_THROW(renderer.update(moved), MeshError);
  moved = sphere.positions;
  moved[3].x() = std::nan("");
  try {
    renderer.update(moved);
    FAIL() << "a NaN position was accepted";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3"), std::string::npos) << e.what();
  }
  Mesh broken = sphere;
  broken.triangles[0][1] = 100000;
  EXPECT_THROW(MeshRenderer(broken, "broken.obj"), MeshError);
}

}  // namespace
}  // namespace ccm::render
