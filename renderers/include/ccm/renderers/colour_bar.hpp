#pragma once
// The legend of a heat map: a vertical bar of the colour map along the right border with the
// range's ends and the scalar's name printed beside it.
#include <ccm/renderers/colour_map.hpp>
#include <ccm/renderers/image.hpp>
#include <filesystem>
#include <string>

namespace ccm::render {

// Throws InputError when the font is missing.
void draw_colour_bar(Image& image, const ColourMap& map, double range_min, double range_max,
                     const std::string& label, const std::filesystem::path& font);

}  // namespace ccm::render
