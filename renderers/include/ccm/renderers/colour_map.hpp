#pragma once
// Scalar-to-colour maps for heat maps, sampled once from OpenImageIO's named maps
// (ImageBufAlgo::color_map) into a table, so per-pixel lookups are cheap and deterministic.
#include <ccm/renderers/image.hpp>
#include <string>
#include <vector>

namespace ccm::render {

class ColourMap {
 public:
  // "viridis", "inferno", "turbo" (and OpenImageIO's other names). Throws InputError naming
  // the map when OpenImageIO does not know it.
  explicit ColourMap(const std::string& name, int entries = 256);

  // Linear-light colour of t in [0, 1] (clamped; NaN gives neutral grey).
  Rgb operator()(double t) const;
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::vector<Rgb> table_;  // linear RGB (OpenImageIO's maps are display-encoded)
};

}  // namespace ccm::render
