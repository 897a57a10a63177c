#pragma once
// What a picture shows: size, lighting and the optional overlays.
#include <ccm/renderers/image.hpp>
#include <ccm/renderers/text.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ccm::render {

struct RenderOptions {
  int width = 512, height = 512;
  Rgb background = {0.92f, 0.92f, 0.92f};
  Rgb surface = {0.55f, 0.58f, 0.65f};  // base colour without a heat map
  Rgb signal = {1.0f, 0.0f, 1.0f};      // highlighted (self-intersecting) faces, unlit
  // Lambert: a headlight along the view plus a fixed key light from above, front and left,
  // both on the two-sided normal so back faces seen through holes are lit too.
  float ambient = 0.08f, headlight = 0.5f, key_light = 0.5f;
  bool ambient_occlusion = false;
  double ao_radius = 0.0;  // 0: a tenth of the mesh's bounding-box diagonal
  bool edges = false;      // draw triangle edges so the mesh resolution is visible
  double edge_width_pixels = 0.6;
  bool colour_bar = true;  // with a heat map: a bar and its range along the right border
  std::filesystem::path font = default_font();  // for the colour bar's range
};

// Per-picture overlays, typically from the validators.
struct Overlay {
  std::vector<std::uint32_t> highlighted_faces;  // painted in RenderOptions::signal
  std::vector<double> vertex_scalar;             // empty, or one value per vertex
  double scalar_min = 0.0, scalar_max = 1.0;     // the colour map's range (values clamp)
  std::string colormap = "viridis";              // viridis, inferno, turbo (OpenImageIO)
  std::string scalar_label;                      // printed with the colour bar's range
};

}  // namespace ccm::render
