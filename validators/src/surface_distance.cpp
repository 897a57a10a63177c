// SurfaceDistances (surface_distance.hpp). Each vertex's search starts from the faces around
// its own counterpart in the other shape: for two shapes of one mesh that are close, one of
// them is usually the nearest or nearly, so FaceGrid::nearest examines only a cell or two
// beyond it. The result of each query is the exact minimum over all faces whatever the start,
// so the parallel loop over vertices only decides who computes which slot; the sums run in
// vertex order afterwards.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <ccm/core/errors.hpp>
#include <ccm/validators/surface_distance.hpp>
#include <cmath>
#include <limits>

#include "face_grid.hpp"
#include "same_faces_hausdorff.hpp"

namespace ccm::validators {
namespace {

// Vertices per task: a query costs about a microsecond, so smaller tasks would cost more to
// schedule than they save.
constexpr std::size_t kVertexGrain = 512;

}  // namespace

struct SurfaceDistances::State {
  State(std::span<const Triangle> faces, std::size_t vertex_count)
      : shared(std::vector<Triangle>(faces.begin(), faces.end()), vertex_count) {}
  detail::SharedFaces shared;
};

SurfaceDistances::SurfaceDistances(std::span<const Triangle> faces, std::size_t vertex_count) {
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (const std::uint32_t v : faces[f])
      if (v >= vertex_count)
        throw LogicError(
            fmt::format("SurfaceDistances: face {} names vertex {} of {}", f, v, vertex_count));
  state_ = std::make_unique<State>(faces, vertex_count);
}

SurfaceDistances::~SurfaceDistances() = default;
SurfaceDistances::SurfaceDistances(SurfaceDistances&&) noexcept = default;
SurfaceDistances& SurfaceDistances::operator=(SurfaceDistances&&) noexcept = default;

std::size_t SurfaceDistances::vertex_count() const {
  return state_->shared.vertex_count();
}

std::vector<double> SurfaceDistances::to_surface(std::span<const Vec3> from,
                                                 std::span<const Vec3> to) const {
  const detail::SharedFaces& shared = state_->shared;
  const std::size_t n = shared.vertex_count();
  if (from.size() != n || to.size() != n)
    throw LogicError(fmt::format("SurfaceDistances: {} and {} positions for a mesh of {} vertices",
                                 from.size(), to.size(), n));
  const detail::FaceGrid grid(shared.faces(), to);
  std::vector<double> out(n);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, kVertexGrain),
      [&](const tbb::blocked_range<std::size_t>& range) {
        for (std::size_t v = range.begin(); v != range.end(); ++v) {
          const Vec3& p = from[v];
          detail::NearestFace bound{std::numeric_limits<double>::infinity(), 0};
          for (const std::uint32_t f : shared.faces_around(static_cast<std::uint32_t>(v)))
            grid.consider(p, f, bound);
          out[v] = grid.nearest(p, bound).distance;
        }
      });
  return out;
}

SurfaceDistance SurfaceDistances::symmetric(std::span<const Vec3> a,
                                            std::span<const Vec3> b) const {
  const detail::SharedFaces& shared = state_->shared;
  const std::vector<double> from_a = to_surface(a, b);
  const std::vector<double> from_b = to_surface(b, a);
  // A third of each face's area to each of its corners, in each shape's own geometry.
  const std::size_t n = shared.vertex_count();
  std::vector<double> area_a(n, 0.0), area_b(n, 0.0);
  for (const Triangle& t : shared.faces()) {
    const double third_a = (a[t[1]] - a[t[0]]).cross(a[t[2]] - a[t[0]]).norm() / 6.0;
    const double third_b = (b[t[1]] - b[t[0]]).cross(b[t[2]] - b[t[0]]).norm() / 6.0;
    for (const std::uint32_t v : t) {
      area_a[v] += third_a;
      area_b[v] += third_b;
    }
  }
  double weighted = 0.0, total = 0.0, max = 0.0;
  for (std::size_t v = 0; v < n; ++v) {
    if (shared.faces_around(static_cast<std::uint32_t>(v)).empty()) continue;  // not on the surface
    weighted += area_a[v] * from_a[v] * from_a[v] + area_b[v] * from_b[v] * from_b[v];
    total += area_a[v] + area_b[v];
    max = std::max({max, from_a[v], from_b[v]});
  }
  return {total > 0.0 ? std::sqrt(weighted / total) : std::numeric_limits<double>::quiet_NaN(),
          max};
}

}  // namespace ccm::validators
