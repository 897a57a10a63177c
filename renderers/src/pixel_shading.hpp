#pragma once
// Private to renderers: the colour of a pixel whose primary ray hit the mesh (normals, the
// lights and ambient occlusion, the heat map and highlight overlays, edge lines). The ray
// casting is in mesh_renderer.cpp; both stay in renderers/src, where Embree is.
#include <embree3/rtcore.h>

#include <Eigen/Core>
#include <ccm/core/geometry_types.hpp>
#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/colour_map.hpp>
#include <ccm/renderers/render_options.hpp>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace ccm::render::detail {

using Vec3f = Eigen::Vector3f;

// What shading reads of the renderer's mesh.
struct ShadedMesh {
  RTCScene scene = nullptr;  // for the ambient-occlusion rays
  std::span<const Triangle> triangles;
  std::span<const float> vertex_buffer;  // x, y, z, pad per vertex
  std::span<const Vec3f> vertex_normals;

  Vec3f position(std::uint32_t v) const {
    return Vec3f(vertex_buffer[4 * v], vertex_buffer[4 * v + 1], vertex_buffer[4 * v + 2]);
  }
};

// One lane of a primary-ray packet that hit the mesh.
struct SurfaceHit {
  std::uint32_t face = 0;
  float u = 0.0f, v = 0.0f, w = 0.0f;  // barycentric weights of the 2nd, 3rd and 1st vertex
  float t = 0.0f;                      // along the ray's (not normalised) direction
  Vec3f origin, direction;             // of the ray
  Vec3f view;                          // the direction, normalised
  Vec3f geometric;                     // unit face normal towards the viewer (two-sided)
  Vec3f normal;                        // interpolated vertex normal, on the geometric side
};

SurfaceHit surface_hit(const ShadedMesh& mesh, const RTCRayHit8& packet, int lane);

class PixelShader {
 public:
  // Checks the overlay against the mesh (InputError) and loads its colour map and font, so a
  // bad overlay fails before any ray is cast.
  PixelShader(const ShadedMesh& mesh, const Camera& camera, const RenderOptions& options,
              const Overlay& overlay, double bind_diagonal);

  Rgb colour(const SurfaceHit& hit, int x, int y) const;
  // The heat map's colour map, when the overlay has one.
  const std::optional<ColourMap>& colour_map() const { return colour_map_; }

 private:
  Rgb lit_colour(const SurfaceHit& hit, int x, int y) const;
  float ambient_occlusion(const SurfaceHit& hit, int x, int y) const;
  float edge_coverage(const SurfaceHit& hit) const;

  const ShadedMesh& mesh_;
  const Camera& camera_;
  const RenderOptions& options_;
  const Overlay& overlay_;
  std::vector<std::uint8_t> highlighted_;  // per face, empty without highlighted faces
  std::optional<ColourMap> colour_map_;    // with a heat map only
  double ao_radius_ = 0.0;
  Vec3f key_direction_;
};

}  // namespace ccm::render::detail
