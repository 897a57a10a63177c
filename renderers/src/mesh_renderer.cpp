// The Embree 3 ray caster. Notes on the Debian build of Embree 3.13:
// - ray masks are compiled in, so every ray carries mask = 0xFFFFFFFF or hits nothing;
// - Embree may read a vertex with a 16-byte load, so vertices are stored as x, y, z, pad and
//   one spare vertex is allocated past the end;
// - denormals are flushed (FTZ/DAZ) in the render threads, as Embree asks, and restored
//   afterwards so the caller's floating-point environment is untouched.
#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <xmmintrin.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/renderers/colour_bar.hpp>
#include <ccm/renderers/colour_map.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <cmath>
#include <limits>

#include "pixel_shading.hpp"

namespace ccm::render {
namespace {

constexpr int kTileSize = 16;    // pixels; fixed, so tiling never depends on the thread count
constexpr int kPacketWidth = 8;  // rtcIntersect8: one packet is 8 adjacent pixels of a row

// Embree failing on a validated mesh is nothing the input can cause: an internal error, so a
// LogicError (reported as internal, as the errors.hpp rule has it).
void throw_on_device_error(RTCDevice device, const char* what) {
  const RTCError error = rtcGetDeviceError(device);
  if (error != RTC_ERROR_NONE)
    throw LogicError(fmt::format("Embree: {} failed (error {})", what, static_cast<int>(error)));
}

// One device for the process: creating a device starts Embree's thread machinery, which is
// far too costly per mesh. Embree devices are thread-safe.
RTCDevice shared_device() {
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice(nullptr);
    if (!d) throw LogicError("Embree: cannot create a device (unsupported CPU?)");
    return d;
  }();
  return device;
}

// Sets FTZ/DAZ for the current thread and restores the previous modes on scope exit.
class FlushDenormals {
 public:
  FlushDenormals()
      : flush_zero_(_MM_GET_FLUSH_ZERO_MODE()), denormals_zero_(_MM_GET_DENORMALS_ZERO_MODE()) {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  }
  ~FlushDenormals() {
    _MM_SET_FLUSH_ZERO_MODE(flush_zero_);
    _MM_SET_DENORMALS_ZERO_MODE(denormals_zero_);
  }
  FlushDenormals(const FlushDenormals&) = delete;
  FlushDenormals& operator=(const FlushDenormals&) = delete;

 private:
  unsigned flush_zero_, denormals_zero_;
};

using detail::Vec3f;

void init_ray8(RTCRayHit8& rh, int lane, const Vec3& origin, const Vec3& direction) {
  rh.ray.org_x[lane] = static_cast<float>(origin.x());
  rh.ray.org_y[lane] = static_cast<float>(origin.y());
  rh.ray.org_z[lane] = static_cast<float>(origin.z());
  rh.ray.dir_x[lane] = static_cast<float>(direction.x());
  rh.ray.dir_y[lane] = static_cast<float>(direction.y());
  rh.ray.dir_z[lane] = static_cast<float>(direction.z());
  rh.ray.tnear[lane] = 0.0f;
  rh.ray.tfar[lane] = std::numeric_limits<float>::infinity();
  rh.ray.time[lane] = 0.0f;
  rh.ray.mask[lane] = 0xFFFFFFFFu;
  rh.ray.id[lane] = 0;
  rh.ray.flags[lane] = 0;
  rh.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID[lane] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace

struct MeshRenderer::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  RTCGeometry geometry = nullptr;
  std::vector<Triangle> triangles;
  std::vector<float> vertex_buffer;         // 4 floats per vertex, plus one spare vertex
  std::vector<std::uint32_t> index_buffer;  // 3 per triangle, plus padding
  std::vector<Vec3f> vertex_normals;        // area-weighted, recomputed by update()
  std::vector<std::uint32_t> faces_of_vertex_offsets, faces_of_vertex;  // CSR adjacency
  Eigen::AlignedBox3d current_bounds;
  double bind_diagonal = 1.0;  // sets the default AO radius, equal for every frame

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }

  Vec3f position(std::uint32_t v) const {
    return Vec3f(vertex_buffer[4 * v], vertex_buffer[4 * v + 1], vertex_buffer[4 * v + 2]);
  }

  void store_positions(std::span<const Vec3> positions, const std::string& source) {
    Eigen::AlignedBox3d box;
    for (std::size_t v = 0; v < positions.size(); ++v) {
      if (!positions[v].allFinite())
        throw MeshError(fmt::format("{}: vertex {} has a non-finite position", source, v));
      box.extend(positions[v]);
    }
    current_bounds = box;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t v = r.begin(); v != r.end(); ++v) {
                          vertex_buffer[4 * v] = static_cast<float>(positions[v].x());
                          vertex_buffer[4 * v + 1] = static_cast<float>(positions[v].y());
                          vertex_buffer[4 * v + 2] = static_cast<float>(positions[v].z());
                          vertex_buffer[4 * v + 3] = 0.0f;
                        }
                      });
    compute_vertex_normals();
  }

  // Per vertex, the sum of its faces' area vectors in a fixed order: parallel over vertices
  // and still deterministic.
  void compute_vertex_normals() {
    const std::size_t nv = vertex_normals.size();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 2048),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t v = r.begin(); v != r.end(); ++v) {
                          Vec3f sum = Vec3f::Zero();
                          for (std::uint32_t k = faces_of_vertex_offsets[v];
                               k < faces_of_vertex_offsets[v + 1]; ++k) {
                            const Triangle& t = triangles[faces_of_vertex[k]];
                            const Vec3f a = position(t[0]);
                            sum += (position(t[1]) - a).cross(position(t[2]) - a);
                          }
                          const float norm = sum.norm();
                          vertex_normals[v] = norm > 0 ? Vec3f(sum / norm) : Vec3f::Zero();
                        }
                      });
  }

  void commit() {
    rtcUpdateGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0);
    rtcCommitGeometry(geometry);
    rtcCommitScene(scene);
    throw_on_device_error(device, "scene commit");
  }
};

MeshRenderer::MeshRenderer(const Mesh& mesh, const std::string& source)
    : impl_(std::make_unique<Impl>()) {
  validate_mesh(mesh, source);
  if (mesh.triangle_count() == 0) throw MeshError(fmt::format("{}: no triangles", source));
  Impl& s = *impl_;
  s.device = shared_device();
  s.triangles = mesh.triangles;
  const std::size_t nv = mesh.vertex_count(), nt = mesh.triangle_count();
  s.vertex_buffer.assign(4 * (nv + 1), 0.0f);
  s.index_buffer.assign(3 * nt + 1, 0u);
  for (std::size_t f = 0; f < nt; ++f)
    for (int c = 0; c < 3; ++c) s.index_buffer[3 * f + c] = mesh.triangles[f][c];

  s.faces_of_vertex_offsets.assign(nv + 1, 0);
  for (const Triangle& t : mesh.triangles)
    for (std::uint32_t v : t) ++s.faces_of_vertex_offsets[v + 1];
  for (std::size_t v = 0; v < nv; ++v)
    s.faces_of_vertex_offsets[v + 1] += s.faces_of_vertex_offsets[v];
  s.faces_of_vertex.resize(3 * nt);
  std::vector<std::uint32_t> fill(s.faces_of_vertex_offsets.begin(),
                                  s.faces_of_vertex_offsets.end() - 1);
  for (std::size_t f = 0; f < nt; ++f)
    for (std::uint32_t v : mesh.triangles[f])
      s.faces_of_vertex[fill[v]++] = static_cast<std::uint32_t>(f);
  s.vertex_normals.assign(nv, Vec3f::Zero());
  s.store_positions(mesh.positions, source);
  s.bind_diagonal = std::max(s.current_bounds.diagonal().norm(), 1e-12);

  s.scene = rtcNewScene(s.device);
  rtcSetSceneBuildQuality(s.scene, RTC_BUILD_QUALITY_LOW);
  rtcSetSceneFlags(s.scene, RTC_SCENE_FLAG_DYNAMIC);
  s.geometry = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetGeometryBuildQuality(s.geometry, RTC_BUILD_QUALITY_REFIT);
  rtcSetSharedGeometryBuffer(s.geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                             s.vertex_buffer.data(), 0, 4 * sizeof(float), nv);
  rtcSetSharedGeometryBuffer(s.geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                             s.index_buffer.data(), 0, 3 * sizeof(std::uint32_t), nt);
  rtcCommitGeometry(s.geometry);
  rtcAttachGeometry(s.scene, s.geometry);
  rtcReleaseGeometry(s.geometry);  // the scene holds it now
  rtcCommitScene(s.scene);
  throw_on_device_error(s.device, "scene build");
}

MeshRenderer::~MeshRenderer() = default;
MeshRenderer::MeshRenderer(MeshRenderer&&) noexcept = default;
MeshRenderer& MeshRenderer::operator=(MeshRenderer&&) noexcept = default;

void MeshRenderer::update(std::span<const Vec3> positions) {
  if (positions.size() != vertex_count())
    throw MeshError(fmt::format("renderer update: {} positions for a mesh of {} vertices",
                                positions.size(), vertex_count()));
  FlushDenormals flush;
  impl_->store_positions(positions, "renderer update");
  impl_->commit();
}

std::size_t MeshRenderer::vertex_count() const {
  return impl_->vertex_normals.size();
}
std::size_t MeshRenderer::triangle_count() const {
  return impl_->triangles.size();
}
Eigen::AlignedBox3d MeshRenderer::bounds() const {
  return impl_->current_bounds;
}

std::optional<RayHit> MeshRenderer::intersect(const Vec3& origin, const Vec3& direction) const {
  FlushDenormals flush;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(direction.x());
  rh.ray.dir_y = static_cast<float>(direction.y());
  rh.ray.dir_z = static_cast<float>(direction.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  return RayHit{rh.ray.tfar, rh.hit.primID, rh.hit.u, rh.hit.v};
}

namespace {

// Calls visit(x, y, packet, lane) for every valid pixel of every primary-ray packet, tiles in
// parallel. The packet layout depends only on the image size, never on scheduling.
template <typename Visit>
void trace_primary_rays(RTCScene scene, const Camera& camera, int width, int height,
                        const Visit& visit) {
  const int tiles_x = (width + kTileSize - 1) / kTileSize;
  const int tiles_y = (height + kTileSize - 1) / kTileSize;
  tbb::parallel_for(
      tbb::blocked_range<int>(0, tiles_x * tiles_y), [&](const tbb::blocked_range<int>& r) {
        FlushDenormals flush;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // neighbouring pixels: coherent rays
        for (int tile = r.begin(); tile != r.end(); ++tile) {
          const int tx = (tile % tiles_x) * kTileSize, ty = (tile / tiles_x) * kTileSize;
          for (int y = ty; y < std::min(ty + kTileSize, height); ++y) {
            for (int x0 = tx; x0 < std::min(tx + kTileSize, width); x0 += kPacketWidth) {
              alignas(32) RTCRayHit8 packet;
              alignas(32) int valid[kPacketWidth];
              for (int lane = 0; lane < kPacketWidth; ++lane) {
                const int x = x0 + lane;
                valid[lane] = x < width && x < tx + kTileSize ? -1 : 0;
                Vec3 origin, direction;
                camera.primary_ray(std::min(x, width - 1), y, origin, direction);
                init_ray8(packet, lane, origin, direction);
              }
              rtcIntersect8(valid, scene, &context, &packet);
              for (int lane = 0; lane < kPacketWidth; ++lane)
                if (valid[lane]) visit(x0 + lane, y, packet, lane);
            }
          }
        }
      });
}

void check_size(int width, int height) {
  if (width <= 0 || height <= 0)
    throw LogicError(
        fmt::format("render size {}x{}: width and height must be positive", width, height));
}

// The camera's view and scale, sampled at the requested resolution (so a camera framed at
// 512x512 also renders a 128x128 thumbnail of the same picture).
Camera resized(const Camera& camera, int width, int height) {
  Camera out = camera;
  out.width = width;
  out.height = height;
  return out;
}

}  // namespace

std::vector<std::int64_t> MeshRenderer::face_ids(const Camera& framed, int width,
                                                 int height) const {
  check_size(width, height);
  const Camera camera = resized(framed, width, height);
  std::vector<std::int64_t> ids(static_cast<std::size_t>(width) * height, -1);
  trace_primary_rays(impl_->scene, camera, width, height,
                     [&](int x, int y, const RTCRayHit8& packet, int lane) {
                       if (packet.hit.geomID[lane] != RTC_INVALID_GEOMETRY_ID)
                         ids[static_cast<std::size_t>(y) * width + x] = packet.hit.primID[lane];
                     });
  return ids;
}

// The picture in three steps: the overlay checked and the shading set up (PixelShader), the
// camera's primary rays traced and each hit shaded, then the colour bar drawn over it.
Image MeshRenderer::render(const Camera& framed, const RenderOptions& options,
                           const Overlay& overlay) const {
  check_size(options.width, options.height);
  const Camera camera = resized(framed, options.width, options.height);
  const Impl& s = *impl_;
  const detail::ShadedMesh mesh{s.scene, s.triangles, s.vertex_buffer, s.vertex_normals};
  const detail::PixelShader shader(mesh, camera, options, overlay, s.bind_diagonal);
  Image image(options.width, options.height, options.background);
  trace_primary_rays(s.scene, camera, options.width, options.height,
                     [&](int x, int y, const RTCRayHit8& packet, int lane) {
                       if (packet.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) return;
                       image.set(x, y,
                                 shader.colour(detail::surface_hit(mesh, packet, lane), x, y));
                     });
  if (shader.colour_map() && options.colour_bar)
    draw_colour_bar(image, *shader.colour_map(), overlay.scalar_min, overlay.scalar_max,
                    overlay.scalar_label, options.font);
  return image;
}

}  // namespace ccm::render
