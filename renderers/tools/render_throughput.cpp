// Quick renderer figures without Google Benchmark: BVH build and refit time, time per frame and
// rays per second at 512x512 and 1024x1024 on the 10k- and 1M-vertex cylinders (LBS, 90 deg
// bend, side view, edges on; with and without 8-ray ambient occlusion). The best of `repeats`
// wall-clock runs is reported, with the CPU time of that run (all threads), which stays
// meaningful on a busy machine. bench/ holds the maintained benchmarks.
// Usage: ccm-render-throughput [repeats]
#include <fmt/format.h>
#include <time.h>

#include <algorithm>
#include <ccm/deform/lbs.hpp>
#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <chrono>
#include <thread>

using namespace ccm;
using namespace ccm::render;
using Clock = std::chrono::steady_clock;

double cpu_now() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
double last_cpu = 0;  // CPU seconds (all threads) of the best wall-clock repeat

template <typename F>
double best_seconds(int repeats, F&& f) {
  double best = 1e30;
  for (int i = 0; i < repeats; ++i) {
    const double c0 = cpu_now();
    const auto t0 = Clock::now();
    f();
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    if (wall < best) best = wall, last_cpu = cpu_now() - c0;
  }
  return best;
}

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 5;
  fmt::print("hardware threads: {}\n", std::thread::hardware_concurrency());
  for (int side : {100, 1000}) {
    CylinderParams params;
    params.rings = side;
    params.segments = side;
    const Scene scene = make_cylinder_scene(params);
    const Mesh& bind = scene.rig.bind_mesh;
    LinearBlendSkinning lbs(scene.rig);
    const Frame& frame = scene.animations.front().frames.at(9);  // 90 degrees
    std::vector<Vec3> bent(bind.vertex_count());
    lbs.deform(frame.pose, bent);

    const auto t_build = Clock::now();
    MeshRenderer renderer(bind, "cylinder");
    const double build = std::chrono::duration<double>(Clock::now() - t_build).count();
    bool flip = false;
    const double refit = best_seconds(repeats, [&] {
      renderer.update(flip ? std::span<const Vec3>(bind.positions) : std::span<const Vec3>(bent));
      flip = !flip;
    });
    renderer.update(bent);
    fmt::print(
        "\ncylinder {} vertices, {} triangles ({} deg bend): build {:.1f} ms, refit "
        "(update) {:.1f} ms\n",
        bind.vertex_count(), bind.triangle_count(), frame.angle_deg, build * 1e3, refit * 1e3);
    {
      // How much the refit costs in ray speed: the same frame from a BVH built for it.
      Mesh bent_mesh = bind;
      bent_mesh.positions = bent;
      const MeshRenderer fresh(bent_mesh, "bent cylinder");
      const Camera camera = frame_camera(View::kSide, fresh.bounds(), 512, 512, false);
      const double refitted_s =
          best_seconds(repeats, [&] { (void)renderer.face_ids(camera, 512, 512); });
      const double fresh_s = best_seconds(repeats, [&] { (void)fresh.face_ids(camera, 512, 512); });
      fmt::print(
          "  primary rays only, 512x512: {:.1f} ms on the refitted BVH, {:.1f} ms on a BVH "
          "built for this pose\n",
          refitted_s * 1e3, fresh_s * 1e3);
    }
    for (int size : {512, 1024}) {
      const Camera camera = frame_camera(View::kSide, renderer.bounds(), size, size, false);
      std::size_t hits = 0;
      for (auto id : renderer.face_ids(camera, size, size)) hits += id >= 0;
      for (bool ao : {false, true}) {
        RenderOptions options;
        options.width = options.height = size;
        options.ambient_occlusion = ao;
        options.edges = true;
        const double seconds =
            best_seconds(repeats, [&] { (void)renderer.render(camera, options); });
        const double rays = static_cast<double>(size) * size + (ao ? 8.0 * hits : 0.0);
        fmt::print(
            "  {}x{} {:<13} {:7.1f} ms/frame  {:6.1f} Mrays/s wall  {:6.1f} Mrays per "
            "CPU-second  ({:.0f}% of pixels hit)\n",
            size, size, ao ? "shaded + AO8" : "shaded", seconds * 1e3, rays / seconds * 1e-6,
            rays / last_cpu * 1e-6, 100.0 * hits / (static_cast<double>(size) * size));
      }
    }
  }
}
