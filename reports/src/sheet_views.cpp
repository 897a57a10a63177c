#include "sheet_views.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <ccm/deform/lbs.hpp>
#include <ccm/renderers/colour_bar.hpp>
#include <ccm/renderers/colour_map.hpp>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/joint_focus.hpp>
#include <ccm/reports/vertex_heat.hpp>
#include <chrono>
#include <functional>
#include <optional>

#include "contact_sheet_builder.hpp"

namespace ccm::reports::detail {
namespace {

using Clock = std::chrono::steady_clock;

class Timer {
 public:
  explicit Timer(double& total) : total_(total), start_(Clock::now()) {}
  ~Timer() { total_ += std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  double& total_;
  Clock::time_point start_;
};

// A camera and picture size for `bounds`, within max_size on the longer side.
struct Framing {
  render::Camera camera;
  render::RenderOptions options;
};

Framing frame(render::View view, const Eigen::AlignedBox3d& bounds, int max_size, double margin) {
  Framing out;
  const render::ImageSize size = render::fitted_image_size(view, bounds, max_size, max_size);
  out.options.width = size.width;
  out.options.height = size.height;
  out.options.colour_bar = false;  // one legend per sheet, not one per thumbnail
  out.camera = render::frame_camera(view, bounds, size.width, size.height, true, margin);
  return out;
}

// The sheet with a legend of the colour scale pasted to its right.
render::Image with_legend(const render::Image& sheet, const std::string& colormap, double max,
                          const std::string& label) {
  const render::Rgb background = {1.0f, 1.0f, 1.0f};
  render::Image legend(220, std::max(120, std::min(sheet.height, 420)), background);
  render::draw_colour_bar(legend, render::ColourMap(colormap), 0.0, max, label,
                          render::default_font());
  render::Image out(sheet.width + legend.width, std::max(sheet.height, legend.height), background);
  for (int y = 0; y < sheet.height; ++y)
    for (int x = 0; x < sheet.width; ++x) out.set(x, y, sheet.at(x, y));
  for (int y = 0; y < legend.height; ++y)
    for (int x = 0; x < legend.width; ++x) out.set(sheet.width + x, y, legend.at(x, y));
  return out;
}

std::vector<std::string> row_labels(const std::vector<const SheetSubject*>& rows) {
  std::vector<std::string> labels;
  for (const SheetSubject* row : rows) labels.push_back(row->label);
  return labels;
}

}  // namespace

std::vector<ContactSheetRecord> render_sheet_views(const SheetViewsInput& input,
                                                   render::MeshRenderer& renderer,
                                                   BackgroundWrites& writes,
                                                   SheetViewsTimes& times) {
  const Scene& scene = *input.scene;
  const Rig& rig = scene.rig;
  const std::string animation = input.animation->name;
  const std::string base = fmt::format("images/{}/{}/", scene.name, animation);
  std::vector<ContactSheetRecord> written;

  // Renders one picture, writes it, adds it to the sheet. Nothing for a frame that cannot be
  // shown; an exception other than an interrupt leaves the cell blank.
  const auto picture = [&](ContactSheetBuilder& sheet, std::size_t row, std::size_t column,
                           const SheetSubject& subject, const Framing& framing,
                           const render::Overlay& overlay, const std::string& file,
                           const std::string& caption) {
    const std::size_t f = input.columns[column];
    if (subject.skipped[f] || (*subject.positions)[f].empty()) return;
    throw_if_interrupted();
    render::Image image;
    try {
      Timer timer(times.render_s);
      renderer.update((*subject.positions)[f]);
      image = renderer.render(framing.camera, framing.options, overlay);
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception&) {
      return;
    }
    {
      Timer timer(times.render_s);
      sheet.add(row, column, image, caption);
    }
    writes.png(std::move(image),
               input.folder / fmt::format("{}{}/{}_{:03d}.png", base, subject.label, file, f));
  };
  const auto write_sheet = [&](render::Image image, const std::string& view,
                               const std::string& name) {
    const std::string path = base + name;
    writes.png(std::move(image), input.folder / path);
    written.push_back({scene.name, animation, view, path});
  };

  std::vector<const SheetSubject*> everyone;
  std::vector<const SheetSubject*> methods;
  for (const SheetSubject& subject : input.subjects) {
    everyone.push_back(&subject);
    if (!subject.is_reference) methods.push_back(&subject);
  }

  // The close-up: framed on the joint's neighbourhood over the whole animation, in the
  // method-independent shapes, so every method and frame shares one camera.
  if (const std::optional<std::size_t> j = most_moving_joint(rig, *input.animation)) {
    const Joint& joint = rig.joints[*j];
    const std::vector<std::uint32_t> near = joint_neighbourhood(rig, joint);
    Eigen::AlignedBox3d bounds;
    for (const std::vector<Vec3>& shape : *input.framing)
      for (std::uint32_t v : near)
        if (v < shape.size()) bounds.extend(shape[v]);
    if (!near.empty() && !bounds.isEmpty()) {
      const Framing framing = frame(input.view, bounds, input.max_size, input.margin);
      ContactSheetBuilder sheet(fmt::format("{} / {}: close-up of the {} ({} view)", scene.name,
                                            animation, joint.name, input.view_name),
                                row_labels(everyone), input.column_labels, input.thumbnail_size);
      for (std::size_t r = 0; r < everyone.size(); ++r)
        for (std::size_t c = 0; c < input.columns.size(); ++c) {
          render::Overlay overlay;
          overlay.highlighted_faces = everyone[r]->highlighted[input.columns[c]];
          picture(sheet, r, c, *everyone[r], framing, overlay, "closeup",
                  everyone[r]->captions[input.columns[c]]);
        }
      if (!sheet.empty()) {
        render::Image image;
        {
          Timer timer(times.render_s);
          image = sheet.assemble();
        }
        write_sheet(std::move(image), "closeup", "contact_sheet_closeup.png");
      }
    }
  }

  // Heat maps on the full view. One scale per sheet (every method, every column), rounded, so
  // colours compare across methods and frames. It reaches the 95th percentile of every value in
  // the sheet, not the largest: a few creased vertices would leave the rest of the surface in
  // the map's dark end; larger values clamp to its bright end (each cell's caption has its max).
  struct Heat {
    const char* name;
    const char* colormap;
    const char* label;
    bool needs_reference;
    std::function<std::vector<double>(const std::vector<Vec3>&, std::size_t frame)> scalar;
  };
  const std::vector<Heat> heats = {
      {"heat_distance", "viridis", "distance to the reference's surface (limb radii)", true,
       [&](const std::vector<Vec3>& p, std::size_t f) {
         return vertex_surface_distances(rig.bind_mesh, p, (*input.references)[f], rig.limb_radius);
       }},
      {"heat_strain", "plasma", "edge strain |l/l0 - 1|", false,
       [&](const std::vector<Vec3>& p, std::size_t) {
         return vertex_edge_strain(rig.bind_mesh, p);
       }},
  };
  const Framing full = frame(input.view, input.full_bounds, input.max_size, input.margin);
  for (const Heat& heat : heats) {
    // The reference is a row where the scalar means something for it (its own strain).
    const std::vector<const SheetSubject*>& rows = heat.needs_reference ? methods : everyone;
    std::vector<std::vector<std::vector<double>>> values(
        rows.size(), std::vector<std::vector<double>>(input.columns.size()));
    double largest = 0.0;
    std::vector<double> all;
    {
      Timer timer(times.render_s);
      for (std::size_t r = 0; r < rows.size(); ++r)
        for (std::size_t c = 0; c < input.columns.size(); ++c) {
          const std::size_t f = input.columns[c];
          const std::vector<Vec3>& p = (*rows[r]->positions)[f];
          if (rows[r]->skipped[f] || p.empty()) continue;
          if (heat.needs_reference && (*input.references)[f].empty()) continue;
          bool finite = true;
          for (const Vec3& q : p) finite = finite && q.allFinite();
          if (!finite) continue;
          values[r][c] = heat.scalar(p, f);
          for (double v : values[r][c]) largest = std::max(largest, v);
          all.insert(all.end(), values[r][c].begin(), values[r][c].end());
        }
    }
    double high = 0.0;
    if (!all.empty()) {
      const auto at = all.begin() + static_cast<std::ptrdiff_t>(0.95 * (all.size() - 1));
      std::nth_element(all.begin(), at, all.end());
      high = *at;
    }
    const double scale = nice_scale_max(std::max(high, 0.1 * largest));
    ContactSheetBuilder sheet(
        fmt::format("{} / {}: {} ({} view; colours to the 95th percentile, larger clamp)",
                    scene.name, animation, heat.label, input.view_name),
        row_labels(rows), input.column_labels, input.thumbnail_size);
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (std::size_t c = 0; c < input.columns.size(); ++c) {
        if (values[r][c].empty()) continue;
        render::Overlay overlay;
        overlay.vertex_scalar = values[r][c];
        overlay.scalar_min = 0.0;
        overlay.scalar_max = scale;
        overlay.colormap = heat.colormap;
        const double max = *std::max_element(values[r][c].begin(), values[r][c].end());
        picture(sheet, r, c, *rows[r], full, overlay,
                fmt::format("{}_{}", heat.name, input.view_name), fmt::format("max {:.3g}", max));
      }
    if (sheet.empty()) continue;
    render::Image image;
    {
      Timer timer(times.render_s);
      image = with_legend(sheet.assemble(), heat.colormap, scale, heat.label);
    }
    write_sheet(std::move(image), fmt::format("{} {}", heat.name, input.view_name),
                fmt::format("contact_sheet_{}_{}.png", heat.name, input.view_name));
  }
  return written;
}

}  // namespace ccm::reports::detail
