// Scenario files in TOML. toml++ was chosen over a YAML library because every parsed node
// carries its source region (file, line, column), which is exactly what "a scenario error
// names the file, line and key" needs, and TOML's types (integer vs float vs string) are
// explicit, so a wrong type is an error rather than a silent conversion.
#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <ccm/kernel/cardinal_spline.hpp>
#include <ccm/kernel/ccm.hpp>
#include <ccm/reports/run_memory_estimate.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm_reports_embedded_texts.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "toml_text_check.hpp"

namespace ccm::reports {
namespace {

std::string where(const std::string& source, const toml::source_region& region) {
  if (region.begin.line == 0) return source;
  return fmt::format("{}:{}:{}", source, region.begin.line, region.begin.column);
}

// Reads one TOML table, remembering which keys were consumed so that unknown keys are
// reported (a typo must never be ignored silently).
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, const std::string& source)
      : table_(table), path_(std::move(path)), source_(source) {}

  [[noreturn]] void fail(const toml::node& node, const std::string& key,
                         const std::string& problem) const {
    throw ScenarioError(
        fmt::format("{}: key '{}': {}", where(source_, node.source()), key, problem));
  }
  [[noreturn]] void fail_here(const std::string& problem) const {
    throw ScenarioError(fmt::format("{}: {}{}", where(source_, table_.source()),
                                    path_.empty() ? "" : fmt::format("table '{}': ", path_),
                                    problem));
  }

  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }

  const toml::node* find(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }

  bool get_double(std::string_view key, double& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    if (auto v = node->value_exact<double>()) {
      out = *v;
    } else if (auto i = node->value_exact<int64_t>()) {
      out = static_cast<double>(*i);
    } else {
      fail(*node, key_path(key), fmt::format("expected a number, got {}", type_name(*node)));
    }
    if (!std::isfinite(out)) fail(*node, key_path(key), "must be finite");
    return true;
  }

  bool get_int(std::string_view key, int& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    auto v = node->value_exact<int64_t>();
    if (!v)
      fail(*node, key_path(key), fmt::format("expected an integer, got {}", type_name(*node)));
    if (*v < std::numeric_limits<int>::min() || *v > std::numeric_limits<int>::max())
      fail(*node, key_path(key), "integer out of range");
    out = static_cast<int>(*v);
    return true;
  }

  bool get_string(std::string_view key, std::string& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    auto v = node->value_exact<std::string>();
    if (!v) fail(*node, key_path(key), fmt::format("expected a string, got {}", type_name(*node)));
    out = *v;
    return true;
  }

  bool get_strings(std::string_view key, std::vector<std::string>& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    const toml::array* array = node->as_array();
    if (!array)
      fail(*node, key_path(key),
           fmt::format("expected an array of strings, got {}", type_name(*node)));
    out.clear();
    for (std::size_t i = 0; i < array->size(); ++i) {
      auto v = (*array)[i].value_exact<std::string>();
      if (!v)
        fail((*array)[i], fmt::format("{}[{}]", key_path(key), i),
             fmt::format("expected a string, got {}", type_name((*array)[i])));
      out.push_back(*v);
    }
    return true;
  }

  bool get_doubles(std::string_view key, std::vector<double>& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    const toml::array* array = node->as_array();
    if (!array)
      fail(*node, key_path(key),
           fmt::format("expected an array of numbers, got {}", type_name(*node)));
    out.clear();
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& item = (*array)[i];
      if (auto d = item.value_exact<double>()) {
        out.push_back(*d);
      } else if (auto n = item.value_exact<int64_t>()) {
        out.push_back(static_cast<double>(*n));
      } else {
        fail(item, fmt::format("{}[{}]", key_path(key), i),
             fmt::format("expected a number, got {}", type_name(item)));
      }
    }
    return true;
  }

  const toml::table* get_table(std::string_view key) {
    const toml::node* node = find(key);
    if (!node) return nullptr;
    const toml::table* table = node->as_table();
    if (!table)
      fail(*node, key_path(key), fmt::format("expected a table, got {}", type_name(*node)));
    return table;
  }

  const toml::array* get_array_of_tables(std::string_view key) {
    const toml::node* node = find(key);
    if (!node) return nullptr;
    const toml::array* array = node->as_array();
    if (!array || !array->is_array_of_tables())
      fail(*node, key_path(key),
           fmt::format("expected an array of tables ([[{}]]), got {}", key, type_name(*node)));
    return array;
  }

  // Call last: every key not consumed is an error.
  void reject_unknown_keys() const {
    for (auto&& [key, node] : table_) {
      if (!used_.count(std::string(key.str())))
        throw ScenarioError(fmt::format("{}: key '{}': unknown key", where(source_, key.source()),
                                        key_path(key.str())));
    }
  }

  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

 private:
  static std::string type_name(const toml::node& node) {
    switch (node.type()) {
      case toml::node_type::table:
        return "a table";
      case toml::node_type::array:
        return "an array";
      case toml::node_type::string:
        return "a string";
      case toml::node_type::integer:
        return "an integer";
      case toml::node_type::floating_point:
        return "a float";
      case toml::node_type::boolean:
        return "a boolean";
      case toml::node_type::date:
        return "a date";
      case toml::node_type::time:
        return "a time";
      case toml::node_type::date_time:
        return "a date-time";
      default:
        return "nothing";
    }
  }

  const toml::table& table_;
  std::string path_;
  const std::string& source_;
  std::set<std::string> used_;
};

// Range checks: an impossible value is an error at its own line.
void require(TableReader& reader, std::string_view key, bool ok, const std::string& problem) {
  if (ok) return;
  const toml::node* node = reader.find(key);
  if (node) reader.fail(*node, reader.key_path(key), problem);
  reader.fail_here(fmt::format("key '{}': {}", reader.key_path(key), problem));
}

void read_sweep(TableReader& parent, std::string_view key, AngleSweepSpec& sweep) {
  const toml::table* table = parent.get_table(key);
  if (!table) return;
  TableReader reader(*table, parent.key_path(key), parent.source());
  reader.get_double("first_deg", sweep.first_deg);
  reader.get_double("last_deg", sweep.last_deg);
  reader.get_double("step_deg", sweep.step_deg);
  require(reader, "step_deg", sweep.step_deg > 0.0, "must be > 0");
  require(reader, "last_deg", sweep.last_deg >= sweep.first_deg, "must be >= first_deg");
  require(reader, "last_deg", sweep.last_deg <= 360.0 && sweep.first_deg >= -360.0,
          "angles must lie in [-360, 360] degrees");
  require(reader, "step_deg", (sweep.last_deg - sweep.first_deg) / sweep.step_deg <= 10000.0,
          "more than 10000 frames");
  reader.reject_unknown_keys();
}

SceneSpec read_scene(const toml::table& table, std::size_t index, const std::string& source) {
  TableReader reader(table, fmt::format("scene[{}]", index), source);
  SceneSpec scene;
  std::string kind;
  if (!reader.get_string("kind", kind)) reader.fail_here("missing key 'kind'");
  if (kind == "cylinder") {
    scene.kind = SceneKind::kCylinder;
    scene.rings = 64;
    scene.animations = {"bend"};
  } else if (kind == "arm") {
    scene.kind = SceneKind::kArm;
    scene.rings = 96;
    scene.animations = {"bend", "twist"};
  } else if (kind == "rig") {
    scene.kind = SceneKind::kRig;
    scene.animations = {};
  } else {
    reader.fail(*reader.find("kind"), reader.key_path("kind"),
                fmt::format("'{}' is not a scene kind (cylinder, arm, rig)", kind));
  }
  scene.name = kind;
  reader.get_string("name", scene.name);
  require(reader, "name", !scene.name.empty() && scene.name.find('/') == std::string::npos,
          "must be a non-empty name without '/'");
  if (scene.kind == SceneKind::kRig) {
    std::string path;
    if (!reader.get_string("path", path)) reader.fail_here("missing key 'path' (kind = rig)");
    std::filesystem::path rig_path(path);
    if (rig_path.is_relative() && source != kBuiltInSource)
      rig_path = std::filesystem::path(source).parent_path() / rig_path;
    scene.rig_path = rig_path;
    reader.get_string("animation", scene.rig_animation);
    reader.get_string("mesh", scene.rig_mesh);
    reader.get_strings("joints", scene.rig_joints);
    reader.get_double("scale", scene.rig_scale);
    reader.get_double("frame_rate", scene.rig_frame_rate);
    require(reader, "scale", scene.rig_scale > 0.0, "must be > 0");
    require(reader, "frame_rate", scene.rig_frame_rate > 0.0 && scene.rig_frame_rate <= 1000.0,
            "must lie in (0, 1000]");
    read_sweep(reader, "bend", scene.bend);
  } else {
    reader.get_int("rings", scene.rings);
    reader.get_int("segments", scene.segments);
    require(reader, "rings", scene.rings >= 4 && scene.rings % 2 == 0,
            "must be an even number >= 4");
    require(reader, "segments", scene.segments >= 4, "must be >= 4");
    reader.get_strings("animations", scene.animations);
    const std::set<std::string> allowed = scene.kind == SceneKind::kArm
                                              ? std::set<std::string>{"bend", "twist", "bend+twist"}
                                              : std::set<std::string>{"bend"};
    std::set<std::string> listed;
    for (const std::string& a : scene.animations) {
      require(reader, "animations", allowed.count(a) > 0,
              fmt::format("'{}' is not an animation of a {} scene", a, kind));
      require(reader, "animations", listed.insert(a).second,
              fmt::format("'{}' is listed twice", a));
    }
    require(reader, "animations", !scene.animations.empty(), "must not be empty");
    read_sweep(reader, "bend", scene.bend);
    if (scene.kind == SceneKind::kArm) read_sweep(reader, "twist", scene.twist);
  }
  reader.reject_unknown_keys();
  return scene;
}

std::string bytes_text(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) bytes /= 1024.0, ++u;
  return fmt::format("{:.3g} {}", bytes, units[u]);
}

// Refuses a generated scene whose run would need more memory than `limit`, at the resolution
// key that makes it so, before anything is allocated.
void check_run_size(const toml::table& table, const SceneSpec& scene, std::size_t index,
                    std::size_t methods, double limit, const std::string& source) {
  if (scene.kind == SceneKind::kRig) return;  // bounded by the rig file's size instead
  const double bytes = estimated_run_bytes(scene, methods);
  if (bytes <= limit) return;
  TableReader reader(table, fmt::format("scene[{}]", index), source);
  const std::string key =
      table.contains("segments") && (!table.contains("rings") || scene.segments > scene.rings)
          ? "segments"
          : "rings";
  const std::string problem = fmt::format(
      "{} rings x {} segments = {:.0f} vertices; a run of {:.0f} frames x {} methods needs about "
      "{} ({:.0f} bytes), above the {} limit ([limits] max_run_gib raises it)",
      scene.rings, scene.segments, generated_vertex_count(scene), longest_animation_frames(scene),
      methods, bytes_text(bytes), bytes, bytes_text(limit));
  if (const toml::node* node = table.get(key)) reader.fail(*node, reader.key_path(key), problem);
  reader.fail_here(problem);
}

Better parse_better(TableReader& reader, const std::string& text) {
  if (text == "lower") return Better::kLower;
  if (text == "higher") return Better::kHigher;
  if (text == "closer_to_one") return Better::kCloserToOne;
  if (text == "equal") return Better::kEqual;
  reader.fail(*reader.find("better"), reader.key_path("better"),
              fmt::format("'{}' is not one of lower, higher, closer_to_one, equal", text));
}

Tolerances read_tolerances(const toml::table& table, const std::string& path,
                           const std::string& source, Tolerances tolerances) {
  TableReader reader(table, path, source);
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const toml::table* sub = reader.get_table(name);
    TableReader item(*sub, reader.key_path(name), source);
    if (name == "images") {
      ImageTolerance& images = tolerances.images;
      item.get_double("fail", images.fail);
      item.get_double("fail_percent", images.fail_percent);
      item.get_double("hard_fail", images.hard_fail);
      item.get_double("warn", images.warn);
      require(item, "fail", images.fail >= 0.0, "must be >= 0");
      require(item, "fail_percent", images.fail_percent >= 0.0 && images.fail_percent <= 100.0,
              "must lie in [0, 100]");
      require(item, "hard_fail", images.hard_fail >= images.fail, "must be >= fail");
      require(item, "warn", images.warn >= 0.0 && images.warn <= images.fail,
              "must lie in [0, fail]");
    } else {
      MetricTolerance tolerance =
          tolerances.metrics.count(name) ? tolerances.metrics[name] : MetricTolerance{};
      item.get_double("abs", tolerance.absolute);
      item.get_double("rel", tolerance.relative);
      std::string better;
      if (item.get_string("better", better)) tolerance.better = parse_better(item, better);
      require(item, "abs", tolerance.absolute >= 0.0, "must be >= 0");
      require(item, "rel", tolerance.relative >= 0.0, "must be >= 0");
      tolerances.metrics[name] = tolerance;
    }
    item.reject_unknown_keys();
  }
  return tolerances;
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  detail::check_toml_characters(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& error) {
    throw ScenarioError(fmt::format("{}: {}", where(source, error.source()), error.description()));
  }
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the scenario file", path.string()));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad())
    throw ScenarioError(fmt::format("{}: cannot read the scenario file", path.string()));
  return contents.str();
}

}  // namespace

const char* to_string(Better better) {
  switch (better) {
    case Better::kLower:
      return "lower";
    case Better::kHigher:
      return "higher";
    case Better::kCloserToOne:
      return "closer_to_one";
    case Better::kEqual:
      return "equal";
  }
  return "equal";
}

const std::vector<std::string>& known_methods() {
  static const std::vector<std::string> methods{"lbs", "dqs", "psd", "ccm"};
  return methods;
}

Scenario parse_scenario(std::string_view text, const std::string& source) {
  const toml::table root = parse_toml(text, source);
  TableReader reader(root, "", source);
  Scenario scenario;
  scenario.source = source;
  scenario.text = std::string(text);
  scenario.name = "unnamed";
  reader.get_string("name", scenario.name);

  scenario.methods = known_methods();
  reader.get_strings("methods", scenario.methods);
  require(reader, "methods", !scenario.methods.empty(), "must not be empty");
  std::set<std::string> seen;
  for (const std::string& method : scenario.methods) {
    const auto& known = known_methods();
    require(reader, "methods", std::find(known.begin(), known.end(), method) != known.end(),
            fmt::format("'{}' is not a method (lbs, dqs, psd, ccm)", method));
    require(reader, "methods", seen.insert(method).second,
            fmt::format("'{}' is listed twice", method));
  }

  // Read before the scenes, whose size it bounds.
  double max_run_bytes = kMaxRunBytes;
  if (const toml::table* limits = reader.get_table("limits")) {
    TableReader r(*limits, "limits", source);
    constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
    double gib = kMaxRunBytes / kGiB;
    r.get_double("max_run_gib", gib);
    require(r, "max_run_gib", gib > 0.0 && gib <= 1024.0, "must lie in (0, 1024]");
    r.reject_unknown_keys();
    max_run_bytes = gib * kGiB;
  }
  if (const toml::array* scenes = reader.get_array_of_tables("scene")) {
    std::set<std::string> names;
    for (std::size_t i = 0; i < scenes->size(); ++i) {
      SceneSpec scene = read_scene(*(*scenes)[i].as_table(), i, source);
      check_run_size(*(*scenes)[i].as_table(), scene, i, scenario.methods.size(), max_run_bytes,
                     source);
      if (!names.insert(scene.name).second)
        throw ScenarioError(fmt::format("{}: key 'scene[{}].name': scene '{}' is defined twice",
                                        where(source, (*scenes)[i].source()), i, scene.name));
      scenario.scenes.push_back(std::move(scene));
    }
  }
  if (scenario.scenes.empty()) reader.fail_here("no [[scene]] defined");

  if (const toml::table* ccm = reader.get_table("ccm")) {
    TableReader r(*ccm, "ccm", source);
    r.get_double("alpha", scenario.ccm.alpha);
    r.get_double("tension", scenario.ccm.tension);
    r.get_string("tangent_rule", scenario.ccm.tangent_rule);
    r.get_double("bulge_amplitude", scenario.ccm.bulge_amplitude);
    r.get_double("sample_bend_deg", scenario.ccm.sample_bend_deg);
    r.get_string("sample_blend", scenario.ccm.sample_blend);
    require(r, "alpha", scenario.ccm.alpha >= 0.0 && scenario.ccm.alpha <= 1.0,
            "must lie in [0, 1] (0 uniform, 0.5 centripetal, 1 chord length)");
    require(r, "tension", scenario.ccm.tension >= -1.0 && scenario.ccm.tension <= 1.0,
            "must lie in [-1, 1]");
    require(r, "tangent_rule", tangent_rule_from_string(scenario.ccm.tangent_rule).has_value(),
            "must be \"non_uniform\" or \"paper\"");
    require(r, "sample_blend", sample_blend_from_string(scenario.ccm.sample_blend).has_value(),
            "must be \"collapse\" or \"rbf\"");
    require(r, "bulge_amplitude", scenario.ccm.bulge_amplitude >= 0.0, "must be >= 0");
    require(r, "sample_bend_deg",
            scenario.ccm.sample_bend_deg > 0.0 && scenario.ccm.sample_bend_deg <= 180.0,
            "must lie in (0, 180]");
    r.reject_unknown_keys();
  }
  if (const toml::table* samples = reader.get_table("samples")) {
    TableReader r(*samples, "samples", source);
    r.get_string("source", scenario.samples.source);
    require(r, "source", scenario.samples.source == "dqs" || scenario.samples.source == "reference",
            "must be \"dqs\" or \"reference\"");
    r.reject_unknown_keys();
  }
  if (const toml::table* reference = reader.get_table("reference")) {
    TableReader r(*reference, "reference", source);
    r.get_string("kind", scenario.reference.kind);
    require(r, "kind",
            scenario.reference.kind == "elastic" || scenario.reference.kind == "surface_arap" ||
                scenario.reference.kind == "meshes",
            "must be \"elastic\", \"surface_arap\" or \"meshes\"");
    std::vector<std::string> meshes;
    r.get_strings("meshes", meshes);
    for (const std::string& mesh : meshes) {
      std::filesystem::path path(mesh);
      if (path.is_relative() && source != kBuiltInSource)
        path = std::filesystem::path(source).parent_path() / path;
      scenario.reference.meshes.push_back(path);
    }
    r.get_double("cell_size", scenario.reference.cell_size);
    require(r, "cell_size",
            scenario.reference.cell_size >= 0.05 && scenario.reference.cell_size <= 2.0,
            "must lie in [0.05, 2] limb radii (finer meshes cost cubically more)");
    if (scenario.reference.kind == "meshes") {
      require(r, "meshes", !meshes.empty(), "kind = \"meshes\" needs one mesh file per frame");
      require(r, "kind",
              scenario.scenes.size() == 1 && scenario.scenes.front().animations.size() <= 1,
              "\"meshes\" needs a scenario with one scene and one animation (the meshes are "
              "matched to its frames in order)");
    } else {
      require(r, "meshes", meshes.empty(), "only kind = \"meshes\" takes mesh files");
    }
    r.reject_unknown_keys();
  }
  if (const toml::table* psd = reader.get_table("psd")) {
    TableReader r(*psd, "psd", source);
    r.get_doubles("sample_bends_deg", scenario.psd.sample_bends_deg);
    require(r, "sample_bends_deg", !scenario.psd.sample_bends_deg.empty(), "must not be empty");
    // Each sample is an ARAP solve of the scene and a row of PSD's dense RBF system.
    constexpr std::size_t kMaxSamples = 64;
    require(
        r, "sample_bends_deg", scenario.psd.sample_bends_deg.size() <= kMaxSamples,
        fmt::format("{} samples, more than {}", scenario.psd.sample_bends_deg.size(), kMaxSamples));
    std::set<double> distinct;
    for (double angle : scenario.psd.sample_bends_deg) {
      require(r, "sample_bends_deg", angle > 0.0 && angle <= 180.0,
              fmt::format("{} is outside (0, 180]", angle));
      require(r, "sample_bends_deg", distinct.insert(angle).second,
              fmt::format("{} is listed twice", angle));
    }
    r.reject_unknown_keys();
  }
  if (const toml::table* images = reader.get_table("images")) {
    TableReader r(*images, "images", source);
    r.get_int("width", scenario.images.width);
    r.get_int("height", scenario.images.height);
    r.get_strings("views", scenario.images.views);
    require(r, "width", scenario.images.width >= 8 && scenario.images.width <= 8192,
            "must lie in [8, 8192]");
    require(r, "height", scenario.images.height >= 8 && scenario.images.height <= 8192,
            "must lie in [8, 8192]");
    require(r, "views", !scenario.images.views.empty(), "must not be empty");
    const std::set<std::string> views{"side", "front", "top", "three-quarter"};
    std::set<std::string> listed;
    for (const std::string& view : scenario.images.views) {
      require(r, "views", views.count(view) > 0,
              fmt::format("'{}' is not a view (side, front, top, three-quarter)", view));
      require(r, "views", listed.insert(view).second, fmt::format("'{}' is listed twice", view));
    }
    r.reject_unknown_keys();
  }
  if (const toml::table* checks = reader.get_table("checks")) {
    TableReader r(*checks, "checks", source);
    r.get_double("max_volume_loss", scenario.checks.max_volume_loss);
    r.get_int("max_self_intersection_frames", scenario.checks.max_self_intersection_frames);
    r.get_double("max_rms_to_reference", scenario.checks.max_rms_to_reference);
    require(r, "max_volume_loss", scenario.checks.max_volume_loss >= 0.0, "must be >= 0");
    require(r, "max_self_intersection_frames", scenario.checks.max_self_intersection_frames >= 0,
            "must be >= 0");
    require(r, "max_rms_to_reference", scenario.checks.max_rms_to_reference >= 0.0, "must be >= 0");
    r.reject_unknown_keys();
  }
  if (const toml::table* tolerances = reader.get_table("tolerances"))
    scenario.tolerances = read_tolerances(*tolerances, "tolerances", source, {});
  reader.reject_unknown_keys();
  return scenario;
}

Scenario load_scenario(const std::filesystem::path& path) {
  return parse_scenario(read_file(path), path.string());
}

std::string_view default_scenario_text() {
  return embedded::kDefaultScenario;
}

Scenario default_scenario() {
  return parse_scenario(embedded::kDefaultScenario, std::string(kBuiltInSource));
}

Tolerances load_tolerances(const std::filesystem::path& path) {
  const std::string source = path.string();
  const toml::table root = parse_toml(read_file(path), source);
  TableReader reader(root, "", source);
  const toml::table* table = reader.get_table("tolerances");
  if (!table) reader.fail_here("no [tolerances] table");
  Tolerances tolerances = read_tolerances(*table, "tolerances", source, {});
  reader.reject_unknown_keys();
  return tolerances;
}

}  // namespace ccm::reports
