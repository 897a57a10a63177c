#pragma once
// Cameras and the named views of the reports. A sequence of frames is framed once from the
// bounding box of the whole animation, so every frame shares one camera and one scale and
// differences between frames are differences of the mesh, not of the framing.
#include <ccm/core/geometry_types.hpp>
#include <optional>
#include <span>
#include <string>

namespace ccm::render {

// kSide looks along -z, perpendicular to the bend plane of the generated scenes (the paper's
// Fig. 2 view); kFront looks back down the limb (-x); kTop looks down (-y); kThreeQuarter
// looks from above, in front and to the side.
enum class View { kSide, kFront, kTop, kThreeQuarter };

// "side", "front", "top", "three-quarter". Throws InputError naming the bad name (a view
// comes from a scenario or the command line).
View parse_view(const std::string& name);
std::string view_name(View view);

struct Camera {
  Vec3 position = Vec3(0, 0, 1);
  Vec3 forward = Vec3(0, 0, -1);  // unit; the viewing direction
  Vec3 up = Vec3(0, 1, 0);        // unit, orthogonal to forward
  Vec3 right = Vec3(1, 0, 0);     // forward x up
  bool orthographic = true;
  // Orthographic: half the image height in world units. Perspective: tan(vertical fov / 2).
  double half_height = 1.0;
  int width = 256, height = 256;  // the image the camera was framed for (sets the aspect)

  // Primary ray through pixel (x, y) sampled at its centre; y = 0 is the top row.
  void primary_ray(double pixel_x, double pixel_y, Vec3& origin, Vec3& direction) const;
  // The pixel a world point projects to (continuous coordinates), or nothing when behind
  // a perspective camera.
  std::optional<Eigen::Vector2d> project(const Vec3& point) const;
  // World size of one pixel at ray distance `distance` (for pixel-width lines).
  double pixel_footprint(double distance) const;
};

// A camera at `position` looking at `target`; `up_hint` must not be parallel to the view and
// the size must be positive (LogicError otherwise).
Camera look_at(const Vec3& position, const Vec3& target, const Vec3& up_hint, int width, int height,
               bool orthographic, double half_height_or_tan_half_fov);

// Grows `bounds` by every position: call it for each frame of an animation, then frame the
// camera once from the result.
void extend_bounds(Eigen::AlignedBox3d& bounds, std::span<const Vec3> positions);

// Frames `bounds` for `view`: the projected box fills the image, with `margin` (a fraction of
// the extent, 0 = touching the border) on the tighter side. Perspective uses a 30 degree
// vertical field of view. Throws LogicError for an empty box or a bad size.
Camera frame_camera(View view, const Eigen::AlignedBox3d& bounds, int width, int height,
                    bool orthographic, double margin = 0.05);

// The largest picture within max_width x max_height whose aspect is that of `bounds` seen from
// `view` (margin included), so a long straight limb is not a thin strip across a square of
// background. Neither side is made smaller than a quarter of its maximum (a box seen edge-on
// keeps a usable picture). Frame the camera with the result: frame_camera(view, bounds,
// size.width, size.height, ...). Throws LogicError as frame_camera does.
struct ImageSize {
  int width = 0, height = 0;
};
ImageSize fitted_image_size(View view, const Eigen::AlignedBox3d& bounds, int max_width,
                            int max_height);

}  // namespace ccm::render
