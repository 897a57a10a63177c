// The shading of one pixel: two-sided Lambert lighting (headlight and key light) with
// optional ambient occlusion, then the overlays (highlighted faces, heat map) and edge lines.
#include "pixel_shading.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/renderers/text.hpp>
#include <cmath>
#include <limits>

namespace ccm::render::detail {
namespace {

constexpr int kAoSamples = 8;  // one rtcOccluded8 packet per shaded pixel

// A stable per-pixel hash: the ambient-occlusion pattern is rotated per pixel (no banding)
// yet depends only on the pixel's coordinates.
std::uint32_t pixel_hash(std::uint32_t x, std::uint32_t y) {
  std::uint32_t h = x * 0x9E3779B1u ^ (y + 0x7F4A7C15u) * 0x85EBCA77u;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return h;
}

// An orthonormal basis around a unit normal (Duff et al. 2017), branch-free and stable.
void basis_around(const Vec3f& n, Vec3f& t, Vec3f& b) {
  const float sign = std::copysign(1.0f, n.z());
  const float a = -1.0f / (sign + n.z());
  const float c = n.x() * n.y() * a;
  t = Vec3f(1.0f + sign * n.x() * n.x() * a, sign * c, -sign * n.x());
  b = Vec3f(c, sign + n.y() * n.y() * a, -n.y());
}

float radical_inverse_base2(std::uint32_t i) {
  i = (i << 16u) | (i >> 16u);
  i = ((i & 0x55555555u) << 1u) | ((i & 0xAAAAAAAAu) >> 1u);
  i = ((i & 0x33333333u) << 2u) | ((i & 0xCCCCCCCCu) >> 2u);
  i = ((i & 0x0F0F0F0Fu) << 4u) | ((i & 0xF0F0F0F0u) >> 4u);
  i = ((i & 0x00FF00FFu) << 8u) | ((i & 0xFF00FF00u) >> 8u);
  return static_cast<float>(i) * 2.3283064365386963e-10f;
}

}  // namespace

SurfaceHit surface_hit(const ShadedMesh& mesh, const RTCRayHit8& packet, int lane) {
  SurfaceHit hit;
  hit.face = packet.hit.primID[lane];
  hit.u = packet.hit.u[lane];
  hit.v = packet.hit.v[lane];
  hit.w = 1.0f - hit.u - hit.v;
  hit.t = packet.ray.tfar[lane];
  hit.origin = Vec3f(packet.ray.org_x[lane], packet.ray.org_y[lane], packet.ray.org_z[lane]);
  hit.direction = Vec3f(packet.ray.dir_x[lane], packet.ray.dir_y[lane], packet.ray.dir_z[lane]);
  hit.view = hit.direction.normalized();
  const Triangle& tri = mesh.triangles[hit.face];
  hit.geometric = Vec3f(packet.hit.Ng_x[lane], packet.hit.Ng_y[lane], packet.hit.Ng_z[lane]);
  hit.geometric.normalize();
  if (hit.geometric.dot(hit.view) > 0) hit.geometric = -hit.geometric;  // two-sided
  Vec3f normal = hit.w * mesh.vertex_normals[tri[0]] + hit.u * mesh.vertex_normals[tri[1]] +
                 hit.v * mesh.vertex_normals[tri[2]];
  normal = normal.squaredNorm() > 0 ? Vec3f(normal.normalized()) : hit.geometric;
  if (normal.dot(hit.geometric) < 0) normal = -normal;
  hit.normal = normal;
  return hit;
}

PixelShader::PixelShader(const ShadedMesh& mesh, const Camera& camera, const RenderOptions& options,
                         const Overlay& overlay, double bind_diagonal)
    : mesh_(mesh), camera_(camera), options_(options), overlay_(overlay) {
  if (!overlay.highlighted_faces.empty()) {
    highlighted_.assign(mesh.triangles.size(), 0);
    for (std::uint32_t f : overlay.highlighted_faces) {
      if (f >= mesh.triangles.size())
        throw InputError(
            fmt::format("overlay: highlighted face {} does not exist (the mesh has "
                        "{} faces)",
                        f, mesh.triangles.size()));
      highlighted_[f] = 1;
    }
  }
  const bool heat_map = !overlay.vertex_scalar.empty();
  if (heat_map && overlay.vertex_scalar.size() != mesh.vertex_normals.size())
    throw InputError(fmt::format("overlay: {} scalar values for a mesh of {} vertices",
                                 overlay.vertex_scalar.size(), mesh.vertex_normals.size()));
  if (heat_map && !(overlay.scalar_max > overlay.scalar_min))
    throw InputError(fmt::format("overlay: scalar range [{}, {}] is empty", overlay.scalar_min,
                                 overlay.scalar_max));
  if (heat_map) colour_map_.emplace(overlay.colormap);
  if (heat_map && options.colour_bar) require_font(options.font);  // fail before the work

  ao_radius_ = options.ao_radius > 0 ? options.ao_radius : 0.1 * bind_diagonal;
  key_direction_ = Vec3f(-0.4f, 0.8f, 0.45f).normalized();
}

Rgb PixelShader::colour(const SurfaceHit& hit, int x, int y) const {
  // Highlighted faces are unlit: unmistakable in any light.
  Rgb colour =
      !highlighted_.empty() && highlighted_[hit.face] ? options_.signal : lit_colour(hit, x, y);
  if (options_.edges) {
    const float coverage = edge_coverage(hit);
    for (int k = 0; k < 3; ++k) colour[k] = colour[k] * (1.0f - 0.75f * coverage);
  }
  return colour;
}

Rgb PixelShader::lit_colour(const SurfaceHit& hit, int x, int y) const {
  const float occlusion = options_.ambient_occlusion ? ambient_occlusion(hit, x, y) : 1.0f;
  const float light = options_.ambient * occlusion +
                      options_.headlight * std::max(0.0f, -hit.normal.dot(hit.view)) * occlusion +
                      options_.key_light * std::max(0.0f, hit.normal.dot(key_direction_));
  Rgb base = options_.surface;
  Rgb colour;
  if (colour_map_) {
    const Triangle& tri = mesh_.triangles[hit.face];
    const double value = hit.w * overlay_.vertex_scalar[tri[0]] +
                         hit.u * overlay_.vertex_scalar[tri[1]] +
                         hit.v * overlay_.vertex_scalar[tri[2]];
    base =
        (*colour_map_)((value - overlay_.scalar_min) / (overlay_.scalar_max - overlay_.scalar_min));
    // A heat map must stay readable: less contrast from the light than plain surfaces.
    const float readable = 0.45f + 0.55f * std::min(light, 1.0f);
    for (int c = 0; c < 3; ++c) colour[c] = base[c] * readable;
  } else {
    for (int c = 0; c < 3; ++c) colour[c] = base[c] * light;
  }
  return colour;
}

// The fraction of kAoSamples cosine-weighted rays that leave the hemisphere unblocked within
// the AO radius, mapped to [0.3, 1].
float PixelShader::ambient_occlusion(const SurfaceHit& hit, int x, int y) const {
  const Vec3f hit_point = hit.origin + hit.t * hit.direction;
  const float epsilon = static_cast<float>(1e-3 * ao_radius_);
  const Vec3f origin = hit_point + hit.geometric * epsilon;
  Vec3f tangent, bitangent;
  basis_around(hit.normal, tangent, bitangent);
  const float rotation =
      static_cast<float>(pixel_hash(x, y)) * 2.3283064365386963e-10f * 6.2831853f;
  alignas(32) RTCRay8 rays;
  alignas(32) int valid[kAoSamples];
  for (int k = 0; k < kAoSamples; ++k) {
    // Cosine-weighted Hammersley points, rotated per pixel.
    const float u1 = (static_cast<float>(k) + 0.5f) / kAoSamples;
    const float phi = 6.2831853f * radical_inverse_base2(k) + rotation;
    const float radius = std::sqrt(u1);
    const Vec3f d = tangent * (radius * std::cos(phi)) + bitangent * (radius * std::sin(phi)) +
                    hit.normal * std::sqrt(1.0f - u1);
    valid[k] = -1;
    rays.org_x[k] = origin.x();
    rays.org_y[k] = origin.y();
    rays.org_z[k] = origin.z();
    rays.dir_x[k] = d.x();
    rays.dir_y[k] = d.y();
    rays.dir_z[k] = d.z();
    rays.tnear[k] = 0.0f;
    rays.tfar[k] = static_cast<float>(ao_radius_);
    rays.time[k] = 0.0f;
    rays.mask[k] = 0xFFFFFFFFu;
    rays.id[k] = 0;
    rays.flags[k] = 0;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded8(valid, mesh_.scene, &context, &rays);
  int open = 0;
  for (int k = 0; k < kAoSamples; ++k) open += rays.tfar[k] >= 0.0f ? 1 : 0;
  return 0.3f + 0.7f * static_cast<float>(open) / kAoSamples;
}

// How much of the pixel an edge line covers, in [0, 1]. The distance to the nearest edge in
// world units is the barycentric weight times the height of the triangle over the opposite
// edge; the line is drawn where it is under the line width.
float PixelShader::edge_coverage(const SurfaceHit& hit) const {
  const Triangle& tri = mesh_.triangles[hit.face];
  const Vec3f a = mesh_.position(tri[0]), b = mesh_.position(tri[1]), c = mesh_.position(tri[2]);
  const float double_area = (b - a).cross(c - a).norm();
  const float bary[3] = {hit.w, hit.u, hit.v};
  const float opposite[3] = {(c - b).norm(), (c - a).norm(), (b - a).norm()};
  float distance = std::numeric_limits<float>::infinity();
  float smallest_height = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 3; ++i)
    if (opposite[i] > 0) {
      const float height = double_area / opposite[i];
      distance = std::min(distance, bary[i] * height);
      smallest_height = std::min(smallest_height, height);
    }
  const float footprint = static_cast<float>(camera_.pixel_footprint(hit.t));
  const float line = static_cast<float>(options_.edge_width_pixels) * footprint;
  // Triangles only a few pixels across would be all edge: fade their lines out, so a
  // million-vertex mesh reads as a surface rather than as a black smear.
  const float pixels_across = footprint > 0 ? smallest_height / footprint : 0.0f;
  const float fade = std::clamp((pixels_across - 3.0f) / 5.0f, 0.0f, 1.0f);
  return line > 0 ? fade * std::clamp(1.0f - distance / line, 0.0f, 1.0f) : 0.0f;
}

}  // namespace ccm::render::detail
