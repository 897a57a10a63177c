// The settings tables of a scenario: [limits], [ccm], [samples], [reference], [psd], [cor],
// [ddm] and [images]. Names are parsed into the kernel's enums here, once; every value is checked
// at its own line, in the order the tables have always been checked (so a file with several
// mistakes reports the same one first).
#include <fmt/format.h>

#include <ccm/reports/run_memory_estimate.hpp>
#include <set>

#include "scenario_reader.hpp"

namespace ccm::reports::detail {

double read_max_run_bytes(TableReader& root) {
  const toml::table* limits = root.get_table("limits");
  if (!limits) return kMaxRunBytes;
  TableReader r(*limits, "limits", root.source());
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  double gib = kMaxRunBytes / kGiB;
  read_in_range(
      r, "max_run_gib", gib, [](double v) { return v > 0.0 && v <= 1024.0; },
      "must lie in (0, 1024]");
  r.reject_unknown_keys();
  return gib * kGiB;
}

void read_ccm(const toml::table& table, const std::string& source, CcmSettings& ccm) {
  TableReader r(table, "ccm", source);
  // The names as written (the defaults' names when absent), parsed below in check order.
  std::string tangent_rule = to_string(ccm.tangent_rule);
  std::string sample_blend = to_string(ccm.sample_blend);
  std::string spline_frame = to_string(ccm.spline_frame);
  std::string knot_rule = to_string(ccm.knot_rule);
  r.get_double("alpha", ccm.alpha);
  r.get_double("tension", ccm.tension);
  r.get_string("tangent_rule", tangent_rule);
  r.get_double("bulge_amplitude", ccm.bulge_amplitude);
  r.get_double("sample_bend_deg", ccm.sample_bend_deg);
  r.get_string("sample_blend", sample_blend);
  r.get_double("fig3_bulge_amplitude", ccm.fig3_bulge_amplitude);
  r.get_string("spline_frame", spline_frame);
  r.get_string("knot_rule", knot_rule);
  r.get_double("knot_min_weight", ccm.knot_min_weight);
  r.get_int("lbs_ring_stride", ccm.lbs_ring_stride);
  r.get_int("ring_chain_reach", ccm.ring_chain_reach);
  parse_choice(r, "spline_frame", spline_frame, spline_frame_from_string, ccm.spline_frame,
               "must be \"bone\" or \"world\"");
  parse_choice(r, "knot_rule", knot_rule, knot_rule_from_string, ccm.knot_rule,
               "must be \"rigid\" or \"blend_rings\"");
  require(r, "knot_min_weight", ccm.knot_min_weight > 0.5 && ccm.knot_min_weight <= 1.0,
          "must lie in (0.5, 1]");
  require(r, "lbs_ring_stride", ccm.lbs_ring_stride >= 1, "must be >= 1");
  require(r, "ring_chain_reach", ccm.ring_chain_reach >= 0, "must be >= 0 (0: column chains only)");
  require(r, "fig3_bulge_amplitude", ccm.fig3_bulge_amplitude >= 0.0, "must be >= 0");
  require(r, "alpha", ccm.alpha >= 0.0 && ccm.alpha <= 1.0,
          "must lie in [0, 1] (0 uniform, 0.5 centripetal, 1 chord length)");
  require(r, "tension", ccm.tension >= -1.0 && ccm.tension <= 1.0, "must lie in [-1, 1]");
  parse_choice(r, "tangent_rule", tangent_rule, tangent_rule_from_string, ccm.tangent_rule,
               "must be \"non_uniform\" or \"paper\"");
  parse_choice(r, "sample_blend", sample_blend, sample_blend_from_string, ccm.sample_blend,
               "must be \"collapse\" or \"rbf\"");
  require(r, "bulge_amplitude", ccm.bulge_amplitude >= 0.0, "must be >= 0");
  require(r, "sample_bend_deg", ccm.sample_bend_deg > 0.0 && ccm.sample_bend_deg <= 180.0,
          "must lie in (0, 180]");
  r.reject_unknown_keys();
}

void read_samples(const toml::table& table, const std::string& source, SampleSettings& samples) {
  TableReader r(table, "samples", source);
  r.get_string("source", samples.source);
  require(r, "source", samples.source == "dqs" || samples.source == "reference",
          "must be \"dqs\" or \"reference\"");
  r.reject_unknown_keys();
}

void read_reference(const toml::table& table, const std::string& source,
                    const std::vector<SceneSpec>& scenes, ReferenceSettings& ref) {
  TableReader r(table, "reference", source);
  r.get_string("kind", ref.kind);
  require(r, "kind", ref.kind == "elastic" || ref.kind == "surface_arap" || ref.kind == "meshes",
          "must be \"elastic\", \"surface_arap\" or \"meshes\"");
  std::vector<std::string> meshes;
  r.get_strings("meshes", meshes);
  for (const std::string& mesh : meshes) ref.meshes.push_back(relative_to_scenario(mesh, source));
  const auto within = [](double low, double high) {
    return [=](double v) { return v >= low && v <= high; };
  };
  // 0 or less is refused rather than read as "no budget": a budget typed as 0 must not
  // silently mean a run without end. A run that wants none sets the largest value.
  read_in_range(
      r, "budget_s", ref.budget_s, [](double v) { return v > 0.0 && v <= 1e6; },
      "must lie in (0, 1e6] seconds (1e6, eleven days, is as good as no budget)");
  read_in_range(r, "cell_size", ref.cell_size, within(0.05, 2.0),
                "must lie in [0.05, 2] limb radii (finer meshes cost cubically more)");
  read_in_range(
      r, "core_radius", ref.core_radius, [](double v) { return v > 0.0 && v <= 0.5; },
      "must lie in (0, 0.5] of the local limb radius (a bone is at most half the limb)");
  read_in_range(r, "core_stop", ref.core_stop, within(0.0, 4.0), "must lie in [0, 4] joint radii");
  read_in_range(
      r, "poisson_ratio", ref.poisson_ratio, [](double v) { return v >= 0.0 && v <= 0.495; },
      "must lie in [0, 0.495] (0.5 is incompressible, which linear tets lock on)");
  read_in_range(r, "contact_gap", ref.contact_gap, within(0.0, 0.2),
                "must lie in [0, 0.2] limb radii");
  read_in_range(
      r, "contact_reach", ref.contact_reach, [](double v) { return v > 0.0 && v <= 20.0; },
      "must lie in (0, 20] (times the joint's radius plus blend half-width)");
  read_in_range(r, "contact_stiffness", ref.contact_stiffness, within(1.0, 1e6),
                "must lie in [1, 1e6] (times the tissue's own stiffness)");
  read_in_range(
      r, "solve_reach", ref.solve_reach, [](double v) { return v > 0.0 && v <= 100.0; },
      "must lie in (0, 100] (times the joint's radius plus blend half-width)");
  read_in_range(r, "max_step_deg", ref.max_step_deg, within(0.5, 90.0),
                "must lie in [0.5, 90] degrees");
  read_in_range(
      r, "max_iterations", ref.max_iterations, [](int v) { return v >= 1 && v <= 1000; },
      "must lie in [1, 1000]");
  read_in_range(r, "tolerance", ref.tolerance, within(1e-14, 1e-4),
                "must lie in [1e-14, 1e-4] (Newton's decrement over mu x the tissue's volume)");
  if (ref.kind == "meshes") {
    require(r, "meshes", !meshes.empty(), "kind = \"meshes\" needs one mesh file per frame");
    require(r, "kind", scenes.size() == 1 && scenes.front().animations.size() <= 1,
            "\"meshes\" needs a scenario with one scene and one animation (the meshes are "
            "matched to its frames in order)");
  } else {
    require(r, "meshes", meshes.empty(), "only kind = \"meshes\" takes mesh files");
  }
  r.reject_unknown_keys();
}

void read_psd(const toml::table& table, const std::string& source, PsdSettings& psd) {
  TableReader r(table, "psd", source);
  r.get_doubles("sample_bends_deg", psd.sample_bends_deg);
  require(r, "sample_bends_deg", !psd.sample_bends_deg.empty(), "must not be empty");
  // Each sample is an ARAP solve of the scene and a row of PSD's dense RBF system.
  constexpr std::size_t kMaxSamples = 64;
  require(r, "sample_bends_deg", psd.sample_bends_deg.size() <= kMaxSamples,
          fmt::format("{} samples, more than {}", psd.sample_bends_deg.size(), kMaxSamples));
  std::set<double> distinct;
  for (double angle : psd.sample_bends_deg) {
    require(r, "sample_bends_deg", angle > 0.0 && angle <= 180.0,
            fmt::format("{} is outside (0, 180]", angle));
    require(r, "sample_bends_deg", distinct.insert(angle).second,
            fmt::format("{} is listed twice", angle));
  }
  r.reject_unknown_keys();
}

void read_cor(const toml::table& table, const std::string& source, CorParams& cor) {
  TableReader r(table, "cor", source);
  read_in_range(
      r, "sigma", cor.sigma, [](double v) { return v > 0.0 && v <= 10.0; },
      "must lie in (0, 10] (the similarity kernel's width; the paper's is 0.1)");
  read_in_range(
      r, "subdivision_threshold", cor.subdivision_threshold,
      [](double v) { return v >= 0.0 && v <= 1.0; },
      "must lie in [0, 1] (0: no subdivision of the integral's triangles)");
  r.reject_unknown_keys();
}

void read_ddm(const toml::table& table, const std::string& source, DdmParams& ddm) {
  TableReader r(table, "ddm", source);
  read_in_range(
      r, "p", ddm.iterations, [](int v) { return v >= 1 && v <= 1000; },
      "must lie in [1, 1000] (smoothing steps)");
  read_in_range(
      r, "lambda", ddm.lambda, [](double v) { return v >= 0.0 && v <= 1e3; },
      "must lie in [0, 1000] (0: no smoothing, LBS)");
  read_in_range(
      r, "kappa", ddm.kappa, [](double v) { return v >= 0.0 && v <= 1e3; },
      "must lie in [0, lambda]");
  require(r, "kappa", ddm.kappa <= ddm.lambda,
          fmt::format("must not exceed lambda ({})", ddm.lambda));
  read_in_range(
      r, "alpha", ddm.alpha, [](double v) { return v >= 0.0 && v < 1.0; },
      "must lie in [0, 1) (1 leaves no rotation to fit)");
  read_in_range(
      r, "omega_threshold", ddm.omega_threshold, [](double v) { return v >= 0.0 && v <= 0.1; },
      "must lie in [0, 0.1] (bones whose Omega weight is below it are merged)");
  r.reject_unknown_keys();
}

void read_images(const toml::table& table, const std::string& source, ImageSettings& images) {
  TableReader r(table, "images", source);
  r.get_int("width", images.width);
  r.get_int("height", images.height);
  r.get_strings("views", images.views);
  require(r, "width", images.width >= 8 && images.width <= 8192, "must lie in [8, 8192]");
  require(r, "height", images.height >= 8 && images.height <= 8192, "must lie in [8, 8192]");
  require(r, "views", !images.views.empty(), "must not be empty");
  const std::set<std::string> views{"side", "front", "top", "three-quarter"};
  std::set<std::string> listed;
  for (const std::string& view : images.views) {
    require(r, "views", views.count(view) > 0,
            fmt::format("'{}' is not a view (side, front, top, three-quarter)", view));
    require(r, "views", listed.insert(view).second, fmt::format("'{}' is listed twice", view));
  }
  r.reject_unknown_keys();
}

}  // namespace ccm::reports::detail
