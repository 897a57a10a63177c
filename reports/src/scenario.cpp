// Scenario files in TOML. toml++ was chosen over a YAML library because every parsed node
// carries its source region (file, line, column), which is exactly what "a scenario error
// names the file, line and key" needs, and TOML's types (integer vs float vs string) are
// explicit, so a wrong type is an error rather than a silent conversion.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include <algorithm>
#include <ccm/kernel/cardinal_spline.hpp>
#include <ccm/kernel/ccm.hpp>
#include <ccm/kernel/limb_layout_options.hpp>
#include <ccm/reports/rig_library.hpp>
#include <ccm/reports/run_memory_estimate.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm_reports_embedded_texts.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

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

  bool get_bool(std::string_view key, bool& out) {
    const toml::node* node = find(key);
    if (!node) return false;
    auto v = node->value_exact<bool>();
    if (!v) fail(*node, key_path(key), fmt::format("expected a boolean, got {}", type_name(*node)));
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
  } else if (kind == "rig" || kind == "rig_library") {
    scene.kind = SceneKind::kRig;
    scene.animations = {};
  } else {
    reader.fail(*reader.find("kind"), reader.key_path("kind"),
                fmt::format("'{}' is not a scene kind (cylinder, arm, rig, rig_library)", kind));
  }
  scene.name = kind;
  if (kind != "rig_library") {
    reader.get_string("name", scene.name);
    require(reader, "name", !scene.name.empty() && scene.name.find('/') == std::string::npos,
            "must be a non-empty name without '/'");
  }
  const auto relative_to_scenario = [&](const std::string& path) {
    std::filesystem::path result(path);
    if (result.is_relative() && source != kBuiltInSource)
      result = std::filesystem::path(source).parent_path() / result;
    return result;
  };
  if (kind == "rig_library") {
    // The library's own keys; the expansion into one scene per rig is the caller's.
    std::string folder, list, pattern, prefix;
    const bool has_folder = reader.get_string("folder", folder);
    const bool has_list = reader.get_string("list", list);
    if (has_folder == has_list)
      reader.fail_here("a rig_library needs exactly one of 'folder' and 'list'");
    if (reader.get_string("pattern", pattern) && !has_folder)
      reader.fail(*reader.find("pattern"), reader.key_path("pattern"), "only with 'folder'");
    reader.get_string("prefix", prefix);
    scene.library =
        has_folder ? relative_to_scenario(folder).string() : relative_to_scenario(list).string();
    scene.library_is_list = has_list;
    scene.rig_path = pattern;  // while parsing: the folder's glob
    scene.name = prefix;
  } else if (scene.kind == SceneKind::kRig) {
    std::string path;
    if (!reader.get_string("path", path)) reader.fail_here("missing key 'path' (kind = rig)");
    scene.rig_path = relative_to_scenario(path);
  }
  if (scene.kind == SceneKind::kRig) {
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
    reader.get_double("blend_half_width", scene.blend_half_width);
    require(reader, "blend_half_width", scene.blend_half_width >= 0.0,
            "must be >= 0 (0: the scene's own default)");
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

void require_known_methods(TableReader& reader, std::string_view key,
                           const std::vector<std::string>& methods) {
  const auto& known = known_methods();
  for (const std::string& method : methods)
    require(reader, key, std::find(known.begin(), known.end(), method) != known.end(),
            fmt::format("'{}' is not a method ({})", method, fmt::join(known, ", ")));
}

// `from`, `through` (degrees for sweeps, seconds for clips) and `animations` of a check or
// claim table.
void read_frame_range(TableReader& reader, FrameRange& range) {
  reader.get_double("from", range.from);
  reader.get_double("through", range.through);
  reader.get_strings("animations", range.animations);
  require(reader, "through", range.through >= range.from, "must be >= from");
}

// [checks.<name>]: `max` (the limit), `enabled = false` to drop a check the defaults set,
// and the frame range.
void read_limit_check(TableReader& checks, const std::string& name, LimitCheck& check) {
  const toml::table* table = checks.get_table(name);
  if (!table) return;
  TableReader reader(*table, checks.key_path(name), checks.source());
  double max = check.max.value_or(0.0);
  if (reader.get_double("max", max)) check.max = max;
  bool enabled = true;
  reader.get_bool("enabled", enabled);
  if (!enabled) check.max.reset();
  require(reader, "max", !check.max || *check.max >= 0.0, "must be >= 0");
  read_frame_range(reader, check.range);
  reader.reject_unknown_keys();
}

void read_checks(const toml::table& table, const std::string& source, CheckSettings& checks) {
  TableReader reader(table, "checks", source);
  // The flat limits of earlier versions: say where they went instead of "unknown key".
  for (const auto& [old_key, new_table] :
       {std::pair{"max_volume_loss", "volume"},
        std::pair{"max_self_intersection_frames", "self_intersection_frames"},
        std::pair{"max_rms_to_reference", "distance_to_reference"}})
    if (const toml::node* node = reader.find(old_key))
      reader.fail(*node, reader.key_path(old_key),
                  fmt::format("replaced by [checks.{}] max = ... (docs/reports.md)", new_table));
  for (const std::string& name : limit_check_names())
    read_limit_check(reader, name, limit_check(checks, name));
  if (const toml::array* expected = reader.get_array_of_tables("expected")) {
    for (std::size_t i = 0; i < expected->size(); ++i) {
      TableReader item(*(*expected)[i].as_table(), fmt::format("checks.expected[{}]", i), source);
      ExpectedFailure entry;
      if (!item.get_string("check", entry.check)) item.fail_here("missing key 'check'");
      if (!item.get_string("method", entry.method)) item.fail_here("missing key 'method'");
      if (!item.get_string("reason", entry.reason)) item.fail_here("missing key 'reason'");
      item.get_string("scene", entry.scene);
      const auto& names = limit_check_names();
      require(item, "check", std::find(names.begin(), names.end(), entry.check) != names.end(),
              fmt::format("'{}' is not a limit check ({}); claims and the frames and finite "
                          "checks are never expected to fail",
                          entry.check, fmt::join(names, ", ")));
      require_known_methods(item, "method", {entry.method});
      require(item, "reason", !entry.reason.empty(), "must say why the failure is expected");
      item.reject_unknown_keys();
      checks.expected.push_back(entry);
    }
  }
  reader.reject_unknown_keys();
}

ClaimSpec read_claim(const toml::table& table, std::size_t index, const std::string& source) {
  TableReader reader(table, fmt::format("claim[{}]", index), source);
  ClaimSpec claim;
  if (!reader.get_string("id", claim.id)) reader.fail_here("missing key 'id'");
  require(reader, "id",
          !claim.id.empty() && std::all_of(claim.id.begin(), claim.id.end(),
                                           [](char c) {
                                             return (c >= 'a' && c <= 'z') ||
                                                    (c >= '0' && c <= '9') || c == '_';
                                           }),
          "must be a non-empty name of a-z, 0-9 and _");
  if (!reader.get_string("statement", claim.statement)) reader.fail_here("missing key 'statement'");
  std::string kind;
  if (!reader.get_string("kind", kind)) reader.fail_here("missing key 'kind'");
  const std::optional<ClaimKind> parsed = claim_kind_from_string(kind);
  require(reader, "kind", parsed.has_value(),
          fmt::format("'{}' is not a claim kind (volume_kept, fewer_sample_vertices, "
                      "less_collapse, cusp)",
                      kind));
  claim.kind = *parsed;
  if (!reader.get_strings("methods", claim.methods)) reader.fail_here("missing key 'methods'");
  require(reader, "methods", !claim.methods.empty(), "must not be empty");
  require_known_methods(reader, "methods", claim.methods);
  if (reader.get_string("against", claim.against))
    require_known_methods(reader, "against", {claim.against});
  reader.get_strings("scenes", claim.scenes);
  read_frame_range(reader, claim.range);
  switch (claim.kind) {
    case ClaimKind::kVolumeKept:
      reader.get_double("max_loss", claim.max_loss);
      require(reader, "max_loss", claim.max_loss >= 0.0, "must be >= 0");
      break;
    case ClaimKind::kFewerSampleVertices:
      reader.get_int("max_vertices", claim.max_vertices);
      require(reader, "max_vertices", claim.max_vertices >= 0, "must be >= 0");
      break;
    case ClaimKind::kLessCollapse:
      require(reader, "against", !claim.against.empty(),
              "a less_collapse claim needs the method it is compared with");
      break;
    case ClaimKind::kCusp:
      reader.get_double("min_dihedral_deg", claim.min_dihedral_deg);
      reader.get_int("max_extra_pairs", claim.max_extra_pairs);
      require(reader, "min_dihedral_deg",
              claim.min_dihedral_deg >= 0.0 && claim.min_dihedral_deg <= 180.0,
              "must lie in [0, 180]");
      require(reader, "max_extra_pairs", claim.max_extra_pairs >= 0, "must be >= 0");
      break;
  }
  if (claim.kind == ClaimKind::kFewerSampleVertices)
    require(reader, "against", !claim.against.empty(),
            "a fewer_sample_vertices claim needs the method it is compared with");
  reader.reject_unknown_keys();
  return claim;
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

const std::vector<std::string>& limit_check_names() {
  static const std::vector<std::string> names{"volume", "self_intersection_frames",
                                              "distance_to_reference", "volume_loss_vs_lbs",
                                              "self_intersections_vs_reference"};
  return names;
}

LimitCheck& limit_check(CheckSettings& settings, std::string_view name) {
  if (name == "volume") return settings.volume;
  if (name == "self_intersection_frames") return settings.self_intersection_frames;
  if (name == "distance_to_reference") return settings.distance_to_reference;
  if (name == "volume_loss_vs_lbs") return settings.volume_loss_vs_lbs;
  if (name == "self_intersections_vs_reference") return settings.self_intersections_vs_reference;
  throw std::invalid_argument(fmt::format("no limit check named '{}'", name));
}

const LimitCheck& limit_check(const CheckSettings& settings, std::string_view name) {
  return limit_check(const_cast<CheckSettings&>(settings), name);
}

const char* to_string(ClaimKind kind) {
  switch (kind) {
    case ClaimKind::kVolumeKept:
      return "volume_kept";
    case ClaimKind::kFewerSampleVertices:
      return "fewer_sample_vertices";
    case ClaimKind::kLessCollapse:
      return "less_collapse";
    case ClaimKind::kCusp:
      return "cusp";
  }
  return "?";
}

std::optional<ClaimKind> claim_kind_from_string(std::string_view name) {
  for (ClaimKind kind : {ClaimKind::kVolumeKept, ClaimKind::kFewerSampleVertices,
                         ClaimKind::kLessCollapse, ClaimKind::kCusp})
    if (name == to_string(kind)) return kind;
  return std::nullopt;
}

const std::vector<std::string>& known_methods() {
  // The ccm_* methods are CCM ablations and variants (method_factory.hpp).
  static const std::vector<std::string> methods{"lbs",        "dqs",           "psd",
                                                "ccm",        "ccm_no_sample", "ccm_no_free_joint",
                                                "ccm_world",  "ccm_bulge",     "ccm_centripetal",
                                                "ccm_uniform"};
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
            fmt::format("'{}' is not a method ({})", method, fmt::join(known, ", ")));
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
    std::vector<std::pair<std::size_t, SceneSpec>> libraries;  // expanded after the others
    for (std::size_t i = 0; i < scenes->size(); ++i) {
      SceneSpec scene = read_scene(*(*scenes)[i].as_table(), i, source);
      if (!scene.library.empty()) {
        libraries.emplace_back(i, std::move(scene));
        scenario.scenes.emplace_back();  // its place, in the order written
        continue;
      }
      check_run_size(*(*scenes)[i].as_table(), scene, i, scenario.methods.size(), max_run_bytes,
                     source);
      if (!names.insert(scene.name).second)
        throw ScenarioError(fmt::format("{}: key 'scene[{}].name': scene '{}' is defined twice",
                                        where(source, (*scenes)[i].source()), i, scene.name));
      scenario.scenes.push_back(std::move(scene));
    }
    // Each library rig becomes a scene named after its file, in name order, where the
    // library entry was written; a scene of the same name defined on its own (a rig with its
    // own options) replaces it.
    std::vector<SceneSpec> expanded;
    std::size_t next_library = 0;
    for (SceneSpec& scene : scenario.scenes) {
      if (!scene.name.empty()) {
        expanded.push_back(std::move(scene));
        continue;
      }
      const auto& [index, library] = libraries[next_library++];
      std::vector<std::filesystem::path> rigs;
      try {
        rigs = library.library_is_list
                   ? read_rig_list(library.library)
                   : list_rig_folder(library.library, library.rig_path.string());
      } catch (const InputError& error) {
        throw ScenarioError(fmt::format("{}: key 'scene[{}]': {}",
                                        where(source, (*scenes)[index].source()), index,
                                        error.what()));
      }
      const std::vector<std::string> rig_names = rig_scene_names(rigs, library.name);
      for (std::size_t r = 0; r < rigs.size(); ++r) {
        if (!names.insert(rig_names[r]).second) continue;  // defined on its own
        SceneSpec rig = library;
        rig.name = rig_names[r];
        rig.rig_path = rigs[r];
        expanded.push_back(std::move(rig));
      }
    }
    scenario.scenes = std::move(expanded);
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
    r.get_double("fig3_bulge_amplitude", scenario.ccm.fig3_bulge_amplitude);
    r.get_string("spline_frame", scenario.ccm.spline_frame);
    r.get_string("knot_rule", scenario.ccm.knot_rule);
    r.get_double("knot_min_weight", scenario.ccm.knot_min_weight);
    r.get_int("lbs_ring_stride", scenario.ccm.lbs_ring_stride);
    r.get_int("ring_chain_reach", scenario.ccm.ring_chain_reach);
    require(r, "spline_frame", spline_frame_from_string(scenario.ccm.spline_frame).has_value(),
            "must be \"bone\" or \"world\"");
    require(r, "knot_rule", knot_rule_from_string(scenario.ccm.knot_rule).has_value(),
            "must be \"rigid\" or \"blend_rings\"");
    require(r, "knot_min_weight",
            scenario.ccm.knot_min_weight > 0.5 && scenario.ccm.knot_min_weight <= 1.0,
            "must lie in (0.5, 1]");
    require(r, "lbs_ring_stride", scenario.ccm.lbs_ring_stride >= 1, "must be >= 1");
    require(r, "ring_chain_reach", scenario.ccm.ring_chain_reach >= 0,
            "must be >= 0 (0: column chains only)");
    require(r, "fig3_bulge_amplitude", scenario.ccm.fig3_bulge_amplitude >= 0.0, "must be >= 0");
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
    ReferenceSettings& ref = scenario.reference;
    r.get_double("volume_weight", ref.volume_weight);
    require(r, "volume_weight", ref.volume_weight >= 0.0 && ref.volume_weight <= 1e6,
            "must lie in [0, 1e6]");
    r.get_double("joint_core_fraction", ref.joint_core_fraction);
    require(r, "joint_core_fraction",
            ref.joint_core_fraction >= 0.0 && ref.joint_core_fraction < 1.0,
            "must lie in [0, 1) (the joint's core must stay inside the limb)");
    r.get_double("core_clearance", ref.core_clearance);
    require(r, "core_clearance", ref.core_clearance >= 0.0 && ref.core_clearance <= 4.0,
            "must lie in [0, 4] limb radii");
    r.get_double("contact_gap", ref.contact_gap);
    require(r, "contact_gap", ref.contact_gap >= 0.0 && ref.contact_gap <= 0.2,
            "must lie in [0, 0.2] limb radii");
    r.get_double("contact_reach", ref.contact_reach);
    require(r, "contact_reach", ref.contact_reach > 0.0 && ref.contact_reach <= 20.0,
            "must lie in (0, 20] (times the joint's radius plus blend half-width)");
    r.get_double("contact_weight", ref.contact_weight);
    require(r, "contact_weight", ref.contact_weight >= 0.0 && ref.contact_weight <= 1e4,
            "must lie in [0, 1e4]");
    r.get_double("core_taper", ref.core_taper);
    require(r, "core_taper", ref.core_taper > 0.0 && ref.core_taper <= 4.0, "must lie in (0, 4]");
    r.get_double("max_step_deg", ref.max_step_deg);
    require(r, "max_step_deg", ref.max_step_deg >= 0.5 && ref.max_step_deg <= 90.0,
            "must lie in [0.5, 90] degrees");
    r.get_int("max_iterations", ref.max_iterations);
    require(r, "max_iterations", ref.max_iterations >= 1 && ref.max_iterations <= 100000,
            "must lie in [1, 100000]");
    r.get_double("tolerance", ref.tolerance);
    require(r, "tolerance", ref.tolerance >= 1e-9 && ref.tolerance <= 1e-2,
            "must lie in [1e-9, 1e-2] limb radii");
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
  if (const toml::table* checks = reader.get_table("checks"))
    read_checks(*checks, source, scenario.checks);
  if (const toml::array* claims = reader.get_array_of_tables("claim")) {
    std::set<std::string> ids;
    for (std::size_t i = 0; i < claims->size(); ++i) {
      scenario.claims.push_back(read_claim(*(*claims)[i].as_table(), i, source));
      TableReader item(*(*claims)[i].as_table(), fmt::format("claim[{}]", i), source);
      require(item, "id", ids.insert(scenario.claims.back().id).second,
              fmt::format("'{}' is used by an earlier claim", scenario.claims.back().id));
    }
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
