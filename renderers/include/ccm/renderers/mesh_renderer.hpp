#pragma once
// Ray-cast pictures of one mesh topology on Embree 3. The BVH is built once, for the bind
// positions; update() moves the vertices and refits it, which is what makes rendering every
// frame of an animation cheap. Embree types stay in the source file (pimpl).
#include <ccm/core/mesh.hpp>
#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/image.hpp>
#include <ccm/renderers/render_options.hpp>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace ccm::render {

struct RayHit {
  double distance = 0.0;
  std::uint32_t face = 0;
  double u = 0.0, v = 0.0;  // barycentric weights of the face's 2nd and 3rd vertex
};

class MeshRenderer {
 public:
  // Validates the mesh (MeshError naming `source`) and builds the scene.
  explicit MeshRenderer(const Mesh& topology_and_bind_positions,
                        const std::string& source = "mesh");
  ~MeshRenderer();
  MeshRenderer(MeshRenderer&&) noexcept;
  MeshRenderer& operator=(MeshRenderer&&) noexcept;
  MeshRenderer(const MeshRenderer&) = delete;
  MeshRenderer& operator=(const MeshRenderer&) = delete;

  // New positions for the same topology: copies them into the shared vertex buffer and
  // refits the BVH. Throws MeshError on a wrong count or a non-finite position.
  void update(std::span<const Vec3> positions);

  std::size_t vertex_count() const;
  std::size_t triangle_count() const;
  Eigen::AlignedBox3d bounds() const;  // of the current positions

  // Shaded picture of options.width x options.height pixels; the camera's view and scale are
  // kept and its own size ignored (frame it with the same aspect to avoid stretching).
  // Deterministic: every pixel depends only on its own rays, whatever the thread count.
  // Throws LogicError on a bad size and InputError on a bad overlay.
  Image render(const Camera& camera, const RenderOptions& options,
               const Overlay& overlay = {}) const;

  // Face hit by each pixel's primary ray (-1 for background), same rays as render().
  std::vector<std::int64_t> face_ids(const Camera& camera, int width, int height) const;

  // Nearest hit of one ray (direction need not be unit; distance is in its units).
  std::optional<RayHit> intersect(const Vec3& origin, const Vec3& direction) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ccm::render
