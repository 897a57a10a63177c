// The [[scene]] entries of a scenario: generated limbs (cylinder, arm), rig files, and rig
// libraries expanded into one scene per rig.
#include <fmt/format.h>

#include <ccm/reports/rig_library.hpp>
#include <ccm/reports/run_memory_estimate.hpp>
#include <set>

#include "scenario_reader.hpp"

namespace ccm::reports::detail {
namespace {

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

std::string bytes_text(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 6) bytes /= 1024.0, ++u;
  return fmt::format("{:.3g} {}", bytes, units[u]);
}

}  // namespace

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
    scene.library = has_folder ? relative_to_scenario(folder, source).string()
                               : relative_to_scenario(list, source).string();
    scene.library_is_list = has_list;
    scene.rig_path = pattern;  // while parsing: the folder's glob
    scene.name = prefix;
  } else if (scene.kind == SceneKind::kRig) {
    std::string path;
    if (!reader.get_string("path", path)) reader.fail_here("missing key 'path' (kind = rig)");
    scene.rig_path = relative_to_scenario(path, source);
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

std::vector<SceneSpec> read_scenes(TableReader& reader, std::size_t methods, double max_run_bytes) {
  const std::string& source = reader.source();
  std::vector<SceneSpec> result;
  if (const toml::array* scenes = reader.get_array_of_tables("scene")) {
    std::set<std::string> names;
    std::vector<std::pair<std::size_t, SceneSpec>> libraries;  // expanded after the others
    for (std::size_t i = 0; i < scenes->size(); ++i) {
      SceneSpec scene = read_scene(*(*scenes)[i].as_table(), i, source);
      if (!scene.library.empty()) {
        libraries.emplace_back(i, std::move(scene));
        result.emplace_back();  // its place, in the order written
        continue;
      }
      check_run_size(*(*scenes)[i].as_table(), scene, i, methods, max_run_bytes, source);
      if (!names.insert(scene.name).second)
        throw ScenarioError(fmt::format("{}: key 'scene[{}].name': scene '{}' is defined twice",
                                        where(source, (*scenes)[i].source()), i, scene.name));
      result.push_back(std::move(scene));
    }
    // Each library rig becomes a scene named after its file, in name order, where the
    // library entry was written; a scene of the same name defined on its own (a rig with its
    // own options) replaces it.
    std::vector<SceneSpec> expanded;
    std::size_t next_library = 0;
    for (SceneSpec& scene : result) {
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
    result = std::move(expanded);
  }
  return result;
}

}  // namespace ccm::reports::detail
