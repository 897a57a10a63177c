// Merging shard reports. Everything a single run computes once per scene (import and bind
// warnings, the reference's build warnings) may have been computed by several shards, so the
// shard manifests keep run-wide warnings by source and each source is counted once.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/machine_info.hpp>
#include <ccm/reports/metric_plots.hpp>
#include <ccm/reports/paper_claims.hpp>
#include <ccm/reports/quality_checks.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/reports/report_merge.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <ccm/reports/shard_manifest.hpp>
#include <ccm/reports/sheet_columns.hpp>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "animation_sheets.hpp"
#include "background_writes.hpp"
#include "thumbnail_file.hpp"

namespace ccm::reports {
namespace {

namespace fs = std::filesystem;

struct Part {
  fs::path folder;
  Report report;
  ShardManifest manifest;
};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Reads one shard folder; an empty optional with `why` when it is missing or failed and
// that is allowed.
std::optional<Part> read_part(const fs::path& folder, bool allow_missing, std::string& why) {
  std::error_code ec;
  const auto missing = [&](const std::string& reason) -> std::optional<Part> {
    if (!allow_missing)
      throw ReportError(
          fmt::format("{}: {} (pass --allow-missing to merge the other shards into "
                      "a report marked incomplete)",
                      folder.string(), reason));
    why = fmt::format("{}: {}", folder.string(), reason);
    return std::nullopt;
  };
  if (!fs::is_directory(folder, ec)) {
    if (fs::is_directory(folder.string() + ".failed", ec))
      return missing(fmt::format("the shard failed (see {}.failed/FAILED.txt)", folder.string()));
    return missing("no such shard folder (the shard did not finish)");
  }
  const fs::path report_path = folder / "report.json";
  const std::string text = read_file(report_path);
  if (text.empty()) return missing("no report.json (not a finished shard)");
  Part part;
  part.folder = folder;
  part.report = report_from_json_text(text, report_path.string());
  if (part.report.status == "failed")
    return missing(fmt::format("the shard run failed: {}", part.report.error));
  if (!part.report.shard)
    throw ReportError(fmt::format(
        "{}: not a shard report (written without --shard K/N); merge takes the folders of "
        "`ccm-suite run --shard`",
        report_path.string()));
  const fs::path manifest_path = folder / kShardManifestFile;
  const std::string manifest_text = read_file(manifest_path);
  if (manifest_text.empty())
    throw ReportError(fmt::format("{}: missing; {} is not a complete shard folder",
                                  manifest_path.string(), folder.string()));
  part.manifest = shard_manifest_from_json_text(manifest_text, manifest_path.string());
  if (part.manifest.index != part.report.shard->index ||
      part.manifest.count != part.report.shard->count ||
      part.manifest.scenario_hash != part.report.shard->scenario_hash)
    throw ReportError(
        fmt::format("{}: shard.json and report.json disagree about the shard", folder.string()));
  return part;
}

bool same_plan(const ShardManifest& a, const ShardManifest& b) {
  if (a.units.size() != b.units.size() || a.methods != b.methods || a.views != b.views ||
      a.render != b.render)
    return false;
  for (std::size_t u = 0; u < a.units.size(); ++u)
    if (a.units[u].key() != b.units[u].key() || a.units[u].shard != b.units[u].shard) return false;
  return true;
}

void check_same_run(const Part& first, const Part& part) {
  const auto differ = [&](const std::string& what, const std::string& a, const std::string& b) {
    throw ReportError(fmt::format("{} and {} are not parts of the same run: {} {} vs {}",
                                  first.folder.string(), part.folder.string(), what, a, b));
  };
  if (part.manifest.scenario_hash != first.manifest.scenario_hash)
    differ("scenario hash", first.manifest.scenario_hash, part.manifest.scenario_hash);
  if (part.manifest.count != first.manifest.count)
    differ("shard count", std::to_string(first.manifest.count),
           std::to_string(part.manifest.count));
  if (part.report.suite_version != first.report.suite_version ||
      part.report.git_revision != first.report.git_revision)
    differ("suite revision", first.report.suite_version + " " + first.report.git_revision,
           part.report.suite_version + " " + part.report.git_revision);
  if (!same_plan(first.manifest, part.manifest)) differ("plan", "(shard.json)", "(shard.json)");
}

// Each unit's run, from the part that owns it; and the check that a part holds exactly its
// units.
void check_units(const Part& part) {
  std::multiset<std::string> expected, held;
  for (const WorkUnit& unit : part.manifest.units)
    if (unit.shard == part.manifest.index) expected.insert(unit.key());
  for (const RunRecord& run : part.report.runs) held.insert(run.key());
  if (expected == held) return;
  for (const std::string& key : held)
    if (held.count(key) > 1 || !expected.count(key))
      throw ReportError(fmt::format("{}: unit {} is {} (the shard folder was altered)",
                                    part.folder.string(), key,
                                    held.count(key) > 1 ? "duplicated" : "not in its plan"));
  for (const std::string& key : expected)
    if (!held.count(key))
      throw ReportError(
          fmt::format("{}: unit {} of its plan is missing (the shard folder was "
                      "altered)",
                      part.folder.string(), key));
}

void copy_into(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec)
    throw InputError(
        fmt::format("{}: cannot copy into the merged report: {}", from.string(), ec.message()));
}

}  // namespace

MergeResult merge_shard_reports(const MergeOptions& options, const fs::path& folder) {
  const auto start = std::chrono::steady_clock::now();
  if (options.parts.empty()) throw ReportError("merge: no shard folders given");
  MergeResult result;
  std::map<int, Part> parts;  // by shard index
  for (const fs::path& path : options.parts) {
    throw_if_interrupted();
    std::string why;
    std::optional<Part> part = read_part(path, options.allow_missing, why);
    if (!part) {
      result.notes.push_back(why);
      continue;
    }
    if (!parts.empty()) check_same_run(parts.begin()->second, *part);
    const int index = part->manifest.index;
    if (const auto it = parts.find(index); it != parts.end())
      throw ReportError(fmt::format("{} and {} are both shard {} of {}: each shard once",
                                    it->second.folder.string(), path.string(), index,
                                    part->manifest.count));
    check_units(*part);
    parts.emplace(index, std::move(*part));
  }
  if (parts.empty())
    throw ReportError(
        fmt::format("merge: none of the {} shard folders holds a finished shard:\n  {}",
                    options.parts.size(), fmt::join(result.notes, "\n  ")));

  const Part& first = parts.begin()->second;
  const ShardManifest& plan = first.manifest;
  Report& report = result.report;
  report.suite_version = first.report.suite_version;
  report.git_revision = first.report.git_revision;
  report.created_utc = utc_timestamp();
  report.scenario_name = first.report.scenario_name;
  report.scenario_source = first.report.scenario_source;
  report.scenario_text = first.report.scenario_text;
  report.machine = first.report.machine;
  // Every shard tries to build every scene (for the plan): each has the same failed ones.
  report.failed_scenes = first.report.failed_scenes;
  report.reference_cache.folder = first.report.reference_cache.folder;
  for (int k = 1; k <= plan.count; ++k)
    if (!parts.count(k))
      result.notes.push_back(
          fmt::format("shard {} of {}: not among the merged folders", k, plan.count));

  // Runs in the plan's order (the report's), each from its shard.
  std::map<std::string, const RunRecord*> runs;
  for (const auto& [index, part] : parts) {
    for (const RunRecord& run : part.report.runs) runs[run.key()] = &run;
    const StageTimes& t = part.report.times;
    report.times.deform_s += t.deform_s;
    report.times.reference_s += t.reference_s;
    report.times.reference_mesh_s += t.reference_mesh_s;
    report.times.reference_solve_s += t.reference_solve_s;
    report.times.validate_s += t.validate_s;
    report.times.render_s += t.render_s;
    report.times.write_s += t.write_s;
    report.times.total_s += t.total_s;
    report.reference_cache.hits += part.report.reference_cache.hits;
    report.reference_cache.misses += part.report.reference_cache.misses;
  }
  for (const WorkUnit& unit : plan.units) {
    const auto it = runs.find(unit.key());
    if (it == runs.end()) {
      report.missing_units.push_back(unit.key());
      continue;
    }
    report.runs.push_back(*it->second);
    const fs::path& from = parts.at(unit.shard).folder;
    for (const FrameRecord& frame : report.runs.back().frames)
      for (const auto& [view, path] : frame.images) copy_into(from / path, folder / path);
  }

  // Run-wide warnings: each scene's sources once (the lowest shard that has them); the
  // reference's build warnings, which every shard with a cache miss repeats, at their most.
  std::map<std::string, std::map<std::string, std::map<std::string, std::size_t>>> sources;
  for (const auto& [index, part] : parts)
    for (const auto& [scene, by_source] : part.manifest.warning_sources)
      for (const auto& [source, counts] : by_source) {
        auto& merged = sources[scene];
        if (!merged.count(source)) {
          merged[source] = counts;
        } else if (source == "reference_build") {
          for (const auto& [key, count] : counts)
            merged[source][key] = std::max(merged[source][key], count);
        }
      }
  for (const auto& [scene, by_source] : sources)
    for (const auto& [source, counts] : by_source)
      for (const auto& [key, count] : counts) report.warnings[key] += count;

  Scenario scenario;
  try {
    scenario = parse_scenario(report.scenario_text, report.scenario_source);
  } catch (const ScenarioError& error) {
    throw ReportError(fmt::format("{}: the shards' scenario cannot be read again: {}",
                                  first.folder.string(), error.what()));
  }

  // Contact sheets, per scene and animation in report order, per view; then the animation's
  // close-ups, heat maps and viewer data. The same code as a single run's
  // (animation_sheets.hpp), from what the shards stored.
  std::string viewer_scripts;             // as in run_matrix
  std::map<std::string, Scene> scene_of;  // built again from the scenario, once each
  if (plan.render) {
    std::vector<std::pair<std::string, std::string>> groups;
    for (const WorkUnit& unit : plan.units)
      if (std::find(groups.begin(), groups.end(), std::pair{unit.scene, unit.animation}) ==
          groups.end())
        groups.emplace_back(unit.scene, unit.animation);
    for (const auto& [scene, animation] : groups) {
      const std::string where = scene + "/" + animation;
      const std::vector<std::string>* labels = nullptr;
      for (const auto& [index, part] : parts)
        if (const auto it = part.manifest.column_labels.find(where);
            it != part.manifest.column_labels.end())
          labels = &it->second;
      if (!labels) continue;               // every unit of the animation is missing
      std::vector<const RunRecord*> rows;  // per method; null: missing
      std::vector<const fs::path*> row_folders;
      for (const std::string& method : plan.methods) {
        const auto it = runs.find(where.substr(0, scene.size()) + "/" + method + "/" + animation);
        rows.push_back(it == runs.end() ? nullptr : it->second);
        const WorkUnit* owner = nullptr;
        for (const WorkUnit& unit : plan.units)
          if (unit.scene == scene && unit.method == method && unit.animation == animation)
            owner = &unit;
        row_folders.push_back(owner && parts.count(owner->shard) ? &parts.at(owner->shard).folder
                                                                 : nullptr);
      }
      std::vector<double> angles;
      for (const RunRecord* run : rows)
        if (run && angles.empty())
          for (const FrameRecord& frame : run->frames) angles.push_back(frame.angle_deg);
      if (angles.size() != labels->size()) continue;
      // The reference's row: every shard with a unit of the animation drew the same one; the
      // lowest such shard's.
      const Part* reference_part = nullptr;
      for (const auto& [index, part] : parts)
        if (!reference_part && part.manifest.reference_captions.count(where))
          reference_part = &part;
      const std::vector<std::size_t> columns = sheet_columns(labels->size());
      for (const std::string& view : plan.views) {
        throw_if_interrupted();
        std::vector<std::vector<render::Image>> thumbnails(plan.methods.size());
        for (std::size_t m = 0; m < plan.methods.size(); ++m) {
          thumbnails[m].resize(labels->size());
          if (!rows[m]) continue;
          for (std::size_t f = 0; f < labels->size() && f < rows[m]->frames.size(); ++f)
            if (rows[m]->frames[f].images.count(view))
              thumbnails[m][f] = detail::read_thumbnail(
                  *row_folders[m] / detail::thumbnail_path(scene, animation, plan.methods[m], view,
                                                           static_cast<int>(f)));
        }
        std::vector<render::Image> reference_thumbnails(labels->size());
        if (reference_part)
          for (const std::size_t f : columns) {
            const fs::path thumbnail =
                reference_part->folder /
                detail::thumbnail_path(scene, animation, "reference", view, static_cast<int>(f));
            std::error_code ec;
            if (!fs::exists(thumbnail, ec)) continue;  // not drawn: a blank cell
            reference_thumbnails[f] = detail::read_thumbnail(thumbnail);
            const std::string picture = fmt::format("images/{}/{}/reference/{}_{:03d}.png", scene,
                                                    animation, view, static_cast<int>(f));
            copy_into(reference_part->folder / picture, folder / picture);
          }
        detail::AnimationSheetInput input;
        input.scene = scene;
        input.animation = animation;
        input.view = view;
        input.methods = plan.methods;
        input.columns = columns;
        input.column_labels = *labels;
        input.angles_deg = angles;
        input.thumbnail = [&](std::size_t m, std::size_t f) -> const render::Image* {
          const render::Image& image =
              m < thumbnails.size() ? thumbnails[m][f] : reference_thumbnails[f];
          return image.empty() ? nullptr : &image;
        };
        input.reference_caption = [&](std::size_t f) {
          return reference_part->manifest.reference_captions.at(where).at(f);
        };
        input.record = [&](std::size_t m, std::size_t f) -> const FrameRecord& {
          return rows[m]->frames[f];
        };
        detail::BackgroundWrites writes;
        detail::write_animation_sheets(input, folder, report.contact_sheets, writes);
        writes.rethrow_first();
      }
      // The close-ups, heat maps and viewer need every row: an animation with a missing unit
      // (an incomplete merge) has none.
      if (plan.views.empty() || !reference_part ||
          std::find(rows.begin(), rows.end(), nullptr) != rows.end())
        continue;
      throw_if_interrupted();
      if (!scene_of.count(scene)) {
        const SceneSpec* spec = nullptr;
        for (const SceneSpec& s : scenario.scenes)
          if (s.name == scene) spec = &s;
        if (!spec)
          throw ReportError(fmt::format("{}: scene {} is not in the shards' scenario",
                                        first.folder.string(), scene));
        scene_of.emplace(scene, build_scene(*spec));
      }
      const Scene& built = scene_of.at(scene);
      const Animation* moving = built.find_animation(animation);
      if (!moving || moving->frames.size() != labels->size())
        throw ReportError(fmt::format("{}: the scene built again has no animation {} of {} frames",
                                      first.folder.string(), where, labels->size()));
      std::vector<std::vector<std::vector<Vec3>>> positions(plan.methods.size() + 1);
      detail::AnimationViewsInput views;
      views.scene = &built;
      views.animation = moving;
      for (std::size_t m = 0; m <= plan.methods.size(); ++m) {
        const bool is_reference = m == plan.methods.size();
        const fs::path& from = is_reference ? reference_part->folder : *row_folders[m];
        views.subjects.push_back(detail::read_sheet_subject(
            from / detail::sheet_subject_path(scene, animation,
                                              is_reference ? "reference" : plan.methods[m]),
            positions[m]));
      }
      views.columns = columns;
      views.column_labels = *labels;
      views.view_name = plan.views.front();
      std::vector<std::vector<Vec3>> lbs_frames;
      views.bounds = detail::animation_box(built.rig, *moving, positions.back(), lbs_frames);
      views.lbs_frames = &lbs_frames;
      render::MeshRenderer renderer(built.rig.bind_mesh, built.name);
      detail::SheetViewsTimes times;
      detail::BackgroundWrites writes;
      detail::write_animation_views(views, renderer, folder, viewer_scripts, report, writes, times);
      writes.rethrow_first();
    }
  }

  // Checks and claims over the merged runs, with the scenario's own settings.
  report.checks = evaluate_claims(report, scenario.claims);
  for (CheckRecord& check : evaluate_checks(report, scenario.checks))
    report.checks.push_back(std::move(check));
  throw_if_interrupted();
  write_report_plots(report, folder);
  if (!report.missing_units.empty()) {
    report.status = "incomplete";
    report.error = fmt::format("{} of {} units missing: {}", report.missing_units.size(),
                               plan.units.size(), fmt::join(result.notes, "; "));
  }
  report.times.total_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ccm::reports
