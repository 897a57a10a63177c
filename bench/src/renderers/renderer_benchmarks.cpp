#include "renderer_benchmarks.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <cmath>
#include <map>
#include <memory>

#include "bench_scenes.hpp"
#include "plain_skinning.hpp"

namespace ccm::bench {
namespace {

const std::int64_t kRenderVertexCounts[] = {10000, 1000000};
const int kImageSides[] = {512, 1024};
const int kThreadCounts[] = {1, 2};
constexpr double kBendDeg = 90.0;

struct RenderFixture {
  std::vector<Vec3> bent;  // LBS at 90 degrees: what the reports render
  std::unique_ptr<render::MeshRenderer> renderer;
};

RenderFixture& fixture(std::int64_t nominal_vertices) {
  static std::map<std::int64_t, RenderFixture> cache;
  if (auto it = cache.find(nominal_vertices); it != cache.end()) return it->second;
  const Scene& scene = cylinder_scene(nominal_vertices);
  RenderFixture f;
  f.bent = plain_linear_blend_skinning(scene.rig, bend_pose(scene, kBendDeg));
  f.renderer = std::make_unique<render::MeshRenderer>(scene.rig.bind_mesh, "bench cylinder");
  f.renderer->update(f.bent);
  return cache[nominal_vertices] = std::move(f);
}

render::Camera side_camera(const render::MeshRenderer& r, int side) {
  return render::frame_camera(render::View::kSide, r.bounds(), side, side, true);
}

Eigen::AlignedBox3d box_of(std::span<const Vec3> positions) {
  Eigen::AlignedBox3d box;
  for (const Vec3& p : positions) box.extend(p);
  return box;
}

// A ray down -z through the straight upper arm must hit the tube's +z side: between the
// polygon's inner radius r cos(pi / S) and r from the axis.
std::optional<std::string> check_built(const render::MeshRenderer& r, const Scene& scene) {
  const double radius = scene.rig.limb_radius;
  const double start = 10.0;
  const auto hit = r.intersect(Vec3(0.5, 0.0, start), Vec3(0.0, 0.0, -1.0));
  // The segments round the tube: the vertices of its first ring (x = 0, off the axis; the
  // CCM layout also has chains round rings, so its chain count is not the segment count).
  double segments = 0.0;
  for (const Vec3& p : scene.rig.bind_mesh.positions)
    if (p.x() == 0.0 && (p.y() != 0.0 || p.z() != 0.0)) segments += 1.0;
  const double inner = radius * std::cos(M_PI / segments);
  if (!hit || hit->distance < start - radius - 1e-6 || hit->distance > start - inner + 1e-6)
    return fmt::format("render_bvh_build: the test ray {} the tube where expected",
                       hit ? "misses" : "never reaches");
  return std::nullopt;
}

// Primary rays must be the same rays intersect() casts (checked on a sparse pixel grid) and
// must see the mesh.
std::optional<std::string> check_face_ids(const render::MeshRenderer& r,
                                          const render::Camera& camera,
                                          const std::vector<std::int64_t>& ids) {
  std::size_t hits = 0;
  for (const std::int64_t id : ids) hits += id >= 0;
  if (hits < ids.size() / 20) return fmt::format("render_primary_rays: only {} hits", hits);
  for (std::size_t p = 0; p < ids.size(); p += 97) {
    const int x = static_cast<int>(p % static_cast<std::size_t>(camera.width));
    const int y = static_cast<int>(p / static_cast<std::size_t>(camera.width));
    Vec3 origin, direction;
    camera.primary_ray(x, y, origin, direction);
    const auto hit = r.intersect(origin, direction);
    const std::int64_t expected = hit ? static_cast<std::int64_t>(hit->face) : -1;
    if (expected != ids[p])
      return fmt::format("render_primary_rays: pixel ({}, {}) hit face {}, intersect() says {}", x,
                         y, ids[p], expected);
  }
  return std::nullopt;
}

void bvh_build(benchmark::State& state) {
  const Scene& scene = cylinder_scene(state.range(0));
  if (auto e = check_built(render::MeshRenderer(scene.rig.bind_mesh), scene)) {
    state.SkipWithError(e->c_str());
    return;
  }
  for (auto _ : state) {
    render::MeshRenderer r(scene.rig.bind_mesh);
    benchmark::DoNotOptimize(&r);
  }
  state.SetItemsProcessed(state.iterations() *
                          static_cast<std::int64_t>(scene.rig.bind_mesh.triangle_count()));
  state.counters["triangles"] = static_cast<double>(scene.rig.bind_mesh.triangle_count());
}

void refit(benchmark::State& state) {
  const Scene& scene = cylinder_scene(state.range(0));
  RenderFixture& f = fixture(state.range(0));
  // Alternate between two shapes so every refit really moves the vertices.
  const std::vector<Vec3>& bind = scene.rig.bind_mesh.positions;
  f.renderer->update(bind);
  const Eigen::AlignedBox3d bind_box = f.renderer->bounds(), expected = box_of(bind);
  if (!bind_box.isApprox(expected, 1e-6)) {
    state.SkipWithError("render_refit: bounds after update() are not the new positions' bounds");
    return;
  }
  bool to_bent = true;
  for (auto _ : state) {
    f.renderer->update(to_bent ? std::span<const Vec3>(f.bent) : std::span<const Vec3>(bind));
    to_bent = !to_bent;
  }
  f.renderer->update(f.bent);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(bind.size()));
}

void primary_rays(benchmark::State& state, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const RenderFixture& f = fixture(state.range(0));
  const int side = static_cast<int>(state.range(1));
  const render::Camera camera = side_camera(*f.renderer, side);
  if (auto e = check_face_ids(*f.renderer, camera, f.renderer->face_ids(camera, side, side))) {
    state.SkipWithError(e->c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer->face_ids(camera, side, side));
  state.SetItemsProcessed(state.iterations() * side * side);
}

// The picture must not depend on the thread count and must show the mesh.
std::optional<std::string> check_picture(const render::MeshRenderer& r,
                                         const render::Camera& camera,
                                         const render::RenderOptions& options,
                                         const render::Image& image) {
  render::Image single;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    single = r.render(camera, options);
  }
  if (single.pixels != image.pixels) return "render_frame: picture depends on the thread count";
  std::size_t lit = 0;
  for (std::size_t p = 0; p < image.pixel_count(); ++p)
    lit += image.pixels[3 * p] != options.background[0];
  if (lit < image.pixel_count() / 20) return fmt::format("render_frame: only {} pixels lit", lit);
  return std::nullopt;
}

void frame(benchmark::State& state, int threads, bool with_refit) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const Scene& scene = cylinder_scene(state.range(0));
  const RenderFixture& f = fixture(state.range(0));
  const int side = static_cast<int>(state.range(1));
  const render::Camera camera = side_camera(*f.renderer, side);
  render::RenderOptions options;
  options.width = options.height = side;
  if (auto e = check_picture(*f.renderer, camera, options, f.renderer->render(camera, options))) {
    state.SkipWithError(e->c_str());
    return;
  }
  const std::vector<Vec3>& bind = scene.rig.bind_mesh.positions;
  bool to_bent = false;
  for (auto _ : state) {
    if (with_refit) {
      // A new frame of an animation: new positions, refit, picture.
      f.renderer->update(to_bent ? std::span<const Vec3>(f.bent) : std::span<const Vec3>(bind));
      to_bent = !to_bent;
    }
    benchmark::DoNotOptimize(f.renderer->render(camera, options));
  }
  if (with_refit) f.renderer->update(f.bent);
  state.SetItemsProcessed(state.iterations() * side * side);
}

}  // namespace

void register_renderer_benchmarks() {
  using Fixed = void (*)(benchmark::State&);
  const std::pair<const char*, Fixed> per_mesh[] = {{"render_bvh_build", bvh_build},
                                                    {"render_refit", refit}};
  for (const auto& [name, function] : per_mesh) {
    auto* b = benchmark::RegisterBenchmark(name, function);
    b->ArgName("vertices")->UseRealTime()->Unit(benchmark::kMillisecond);
    for (const std::int64_t n : kRenderVertexCounts) b->Arg(n);
  }
  for (const int threads : kThreadCounts) {
    const auto per_image = [](benchmark::internal::Benchmark* b) {
      b->ArgNames({"vertices", "pixels"})
          ->MeasureProcessCPUTime()
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
      for (const std::int64_t n : kRenderVertexCounts)
        for (const int side : kImageSides) b->Args({n, side});
    };
    per_image(benchmark::RegisterBenchmark(
        fmt::format("render_primary_rays/tbb_threads:{}", threads).c_str(), primary_rays, threads));
    per_image(benchmark::RegisterBenchmark(
        fmt::format("render_frame/tbb_threads:{}", threads).c_str(), frame, threads, false));
    per_image(benchmark::RegisterBenchmark(
        fmt::format("render_frame_with_refit/tbb_threads:{}", threads).c_str(), frame, threads,
        true));
  }
}

}  // namespace ccm::bench
