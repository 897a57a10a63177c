#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/renderers/camera.hpp>
#include <cmath>
#include <stdexcept>

namespace ccm::render {

View parse_view(const std::string& name) {
  if (name == "side") return View::kSide;
  if (name == "front") return View::kFront;
  if (name == "top") return View::kTop;
  if (name == "three-quarter") return View::kThreeQuarter;
  throw InputError(
      fmt::format("view \"{}\": unknown (expected side, front, top or three-quarter)", name));
}

std::string view_name(View view) {
  switch (view) {
    case View::kSide:
      return "side";
    case View::kFront:
      return "front";
    case View::kTop:
      return "top";
    case View::kThreeQuarter:
      return "three-quarter";
  }
  return "side";
}

void Camera::primary_ray(double pixel_x, double pixel_y, Vec3& origin, Vec3& direction) const {
  const double aspect = static_cast<double>(width) / height;
  const double sx = ((pixel_x + 0.5) / width * 2.0 - 1.0) * half_height * aspect;
  const double sy = (1.0 - (pixel_y + 0.5) / height * 2.0) * half_height;
  if (orthographic) {
    origin = position + right * sx + up * sy;
    direction = forward;
  } else {
    origin = position;
    direction = (forward + right * sx + up * sy).normalized();
  }
}

std::optional<Eigen::Vector2d> Camera::project(const Vec3& point) const {
  const Vec3 d = point - position;
  const double depth = d.dot(forward);
  double sx = d.dot(right), sy = d.dot(up);
  if (!orthographic) {
    if (depth <= 0) return std::nullopt;
    sx /= depth;
    sy /= depth;
  }
  const double aspect = static_cast<double>(width) / height;
  const double px = (sx / (half_height * aspect) + 1.0) * 0.5 * width - 0.5;
  const double py = (1.0 - sy / half_height) * 0.5 * height - 0.5;
  return Eigen::Vector2d(px, py);
}

double Camera::pixel_footprint(double distance) const {
  const double world_height = orthographic ? 2.0 * half_height : 2.0 * half_height * distance;
  return world_height / height;
}

Camera look_at(const Vec3& position, const Vec3& target, const Vec3& up_hint, int width, int height,
               bool orthographic, double half_height_or_tan_half_fov) {
  if (width <= 0 || height <= 0)
    throw LogicError(
        fmt::format("camera image size {}x{}: width and height must be positive", width, height));
  Camera camera;
  camera.position = position;
  camera.forward = (target - position).normalized();
  camera.right = camera.forward.cross(up_hint);
  if (camera.right.norm() < 1e-12 || !camera.forward.allFinite())
    throw LogicError("camera: the up hint is parallel to the view direction");
  camera.right.normalize();
  camera.up = camera.right.cross(camera.forward);
  camera.orthographic = orthographic;
  camera.half_height = half_height_or_tan_half_fov;
  camera.width = width;
  camera.height = height;
  return camera;
}

void extend_bounds(Eigen::AlignedBox3d& bounds, std::span<const Vec3> positions) {
  for (const Vec3& p : positions) bounds.extend(p);
}

namespace {
struct ViewDirections {
  Vec3 forward, up;
};
ViewDirections directions_of(View view) {
  switch (view) {
    case View::kSide:
      return {Vec3(0, 0, -1), Vec3(0, 1, 0)};
    case View::kFront:
      return {Vec3(-1, 0, 0), Vec3(0, 1, 0)};
    case View::kTop:
      return {Vec3(0, -1, 0), Vec3(0, 0, -1)};
    case View::kThreeQuarter:
      return {-Vec3(0.55, 0.45, 1.0).normalized(), Vec3(0, 1, 0)};
  }
  return {Vec3(0, 0, -1), Vec3(0, 1, 0)};
}

// Half extents of `bounds` across and up the picture of `view`.
Eigen::Vector2d projected_half_extents(View view, const Eigen::AlignedBox3d& bounds) {
  const ViewDirections dirs = directions_of(view);
  const Vec3 right = dirs.forward.cross(dirs.up).normalized();
  const Vec3 up = right.cross(dirs.forward);
  const Vec3 centre = bounds.center();
  Eigen::Vector2d half(0.0, 0.0);
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 d = bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)) - centre;
    half.x() = std::max(half.x(), std::abs(d.dot(right)));
    half.y() = std::max(half.y(), std::abs(d.dot(up)));
  }
  return half;
}

}  // namespace

ImageSize fitted_image_size(View view, const Eigen::AlignedBox3d& bounds, int max_width,
                            int max_height) {
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite())
    throw LogicError("fitted_image_size: the bounding box is empty or not finite");
  if (max_width <= 0 || max_height <= 0)
    throw LogicError(fmt::format("fitted_image_size: {}x{}: width and height must be positive",
                                 max_width, max_height));
  const Eigen::Vector2d half = projected_half_extents(view, bounds);
  const double box_aspect = std::max(half.x(), 1e-12) / std::max(half.y(), 1e-12);
  const double max_aspect = static_cast<double>(max_width) / max_height;
  ImageSize size{max_width, max_height};
  if (box_aspect > max_aspect)
    size.height = static_cast<int>(std::lround(max_width / box_aspect));
  else
    size.width = static_cast<int>(std::lround(max_height * box_aspect));
  size.width = std::clamp(size.width, std::max(1, max_width / 4), max_width);
  size.height = std::clamp(size.height, std::max(1, max_height / 4), max_height);
  return size;
}

Camera frame_camera(View view, const Eigen::AlignedBox3d& bounds, int width, int height,
                    bool orthographic, double margin) {
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite())
    throw LogicError("frame_camera: the bounding box is empty or not finite");
  if (margin < 0) throw LogicError("frame_camera: margin must not be negative");
  const ViewDirections dirs = directions_of(view);
  const Vec3 centre = bounds.center();
  const Vec3 right = dirs.forward.cross(dirs.up).normalized();
  const Vec3 up = right.cross(dirs.forward);
  double half_right = 0, half_up = 0, half_depth = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 d = bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)) - centre;
    half_right = std::max(half_right, std::abs(d.dot(right)));
    half_up = std::max(half_up, std::abs(d.dot(up)));
    half_depth = std::max(half_depth, std::abs(d.dot(dirs.forward)));
  }
  const double aspect = static_cast<double>(width) / std::max(height, 1);
  // A flat box (a single triangle seen edge-on) still gets a usable, non-zero frame.
  const double half = std::max({half_up, half_right / aspect, 1e-9}) * (1.0 + margin);
  if (orthographic) {
    // Rays start in front of everything; the distance does not change the picture.
    const Vec3 position = centre - dirs.forward * (half_depth * 2.0 + half + 1.0);
    return look_at(position, centre, up, width, height, true, half);
  }
  const double tan_half_fov = std::tan(15.0 * M_PI / 180.0);
  const double distance = half / tan_half_fov + half_depth;
  return look_at(centre - dirs.forward * distance, centre, up, width, height, false, tan_half_fov);
}

}  // namespace ccm::render
