// The run of one scenario. Per scene and animation: reference shapes first (every method's
// distances and the PSD/CCM samples use them), then per method deform every frame, measure
// every frame (in parallel across frames: each frame writes only its own slot, so results
// do not depend on the thread count), then render with one camera shared by every method
// and frame of the animation, so pictures differ only where the meshes differ. A frame whose
// stage throws is recorded as failed and skipped by its later stages; the matrix goes on.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <ccm/kernel/lbs.hpp>
#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/image_io.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/matrix_run.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <ccm/reports/shard_plan.hpp>
#include <ccm/reports/sheet_columns.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <ccm/validators/reference_cache.hpp>
#include <chrono>
#include <cmath>
#include <set>
#include <tuple>

#include "animation_sheets.hpp"
#include "contact_sheet_builder.hpp"
#include "frame_record_from_metrics.hpp"
#include "reference_provider.hpp"
#include "sheet_views.hpp"
#include "thumbnail_file.hpp"

namespace ccm::reports {
namespace {

using Clock = std::chrono::steady_clock;

// The reference's own figures in every frame (null with a reason when undefined).
constexpr const char* kReferenceMetrics[] = {
    "reference_volume_ratio", "reference_self_intersections", "reference_joint_min_distance_ratio",
    "reference_iterations",   "reference_residual",           "reference_inverted_tets"};

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Adds the time of a scope to one stage's total.
class StageTimer {
 public:
  explicit StageTimer(double& total) : total_(total), start_(Clock::now()) {}
  ~StageTimer() { total_ += seconds_since(start_); }

 private:
  double& total_;
  Clock::time_point start_;
};

struct MethodFrames {
  std::string method;
  std::vector<std::vector<Vec3>> positions;       // per frame
  std::vector<validators::FrameMetrics> metrics;  // per frame
  RunRecord record;
};

std::vector<std::string> selected_methods(const Scenario& scenario, const RunOptions& options) {
  if (options.methods.empty()) return scenario.methods;
  const auto& known = known_methods();
  for (const std::string& method : options.methods)
    if (std::find(known.begin(), known.end(), method) == known.end())
      throw UsageError(
          fmt::format("--methods: '{}' is not a method ({})", method, fmt::join(known, ", ")));
  return options.methods;
}

std::vector<const SceneSpec*> selected_scenes(const Scenario& scenario, const RunOptions& options) {
  std::vector<const SceneSpec*> scenes;
  std::set<std::string> not_found(options.scenes.begin(), options.scenes.end());
  for (const SceneSpec& spec : scenario.scenes)
    if (options.scenes.empty() || not_found.erase(spec.name)) scenes.push_back(&spec);
  if (!not_found.empty())
    throw UsageError(fmt::format("--scenes: no scene named '{}' in scenario {}", *not_found.begin(),
                                 scenario.source));
  return scenes;
}

std::vector<std::string> animation_names(const SceneSpec& spec, const Scene& scene) {
  if (spec.kind != SceneKind::kRig) return spec.animations;
  if (scene.animations.empty())
    throw InputError(fmt::format("scene '{}': the rig has no animation", spec.name));
  if (spec.rig_animation.empty()) return {scene.animations.front().name};
  return {spec.rig_animation};
}

// Checked at the start of every stage of every frame: a pending SIGINT/SIGTERM ends the run
// (Interrupted propagates out of the parallel loops), then the test seam may inject a fault.
void enter_stage(const RunOptions& options, const FrameStageEvent& event) {
  throw_if_interrupted();
  if (options.before_frame_stage) options.before_frame_stage(event);
}

// Runs `body` as `stage` of `frame`, unless the frame failed already. Anything it throws
// except an interrupt fails the frame with the exception's message. Returns whether the
// stage completed. Each frame has its own record, so the parallel stages may call it.
template <class Body>
bool guard_stage(FrameRecord& frame, FrameStage stage, Body&& body) {
  if (frame.failed()) return false;
  try {
    body();
    return true;
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& error) {
    frame.error = error.what();
  } catch (...) {
    frame.error = "an exception that is not a std::exception";
  }
  frame.failed_stage = to_string(stage);
  if (frame.error.empty()) frame.error = "an exception without a message";
  return false;
}

// A failed frame's metrics are all null, with the failure as their reason (no number from a
// stage that did not finish), under every name the run's other frames and the validators
// define, so that tables, checks and compare all see the gap. It keeps no images.
void null_failed_frames(RunRecord& record) {
  FrameRecord standard;
  detail::add_frame_metrics(validators::FrameMetrics{}, standard);
  std::set<std::string> names = {"non_finite_vertices"};
  for (const char* name : kReferenceMetrics) names.insert(name);
  for (const auto& [name, value] : standard.metrics) names.insert(name);
  for (const FrameRecord& frame : record.frames)
    if (!frame.failed())
      for (const auto& [name, value] : frame.metrics) names.insert(name);
  for (FrameRecord& frame : record.frames) {
    if (!frame.failed()) continue;
    frame.metrics.clear();
    frame.null_reasons.clear();
    frame.images.clear();
    const std::string reason =
        fmt::format("the frame failed at the {} stage: {}", frame.failed_stage, frame.error);
    for (const std::string& name : names) {
      frame.metrics[name] = std::nullopt;
      frame.null_reasons[name] = reason;
    }
  }
}

std::string image_path(const std::string& scene, const std::string& animation,
                       const std::string& method, const std::string& view, int frame) {
  return fmt::format("images/{}/{}/{}/{}_{:03d}.png", scene, animation, method, view, frame);
}

// The reference's own figures, beside every method's metrics in every frame.
void add_reference_metrics(const detail::ReferenceFrame& reference,
                           const validators::FrameMetrics* own, FrameRecord& record) {
  auto put = [&](const char* name, std::optional<double> value, const std::string& reason) {
    record.metrics[name] = value;
    if (!value) record.null_reasons[name] = reason.empty() ? "undefined" : reason;
  };
  auto measured = [&](const char* name, const validators::Metric* metric) {
    if (!own) return put(name, std::nullopt, reference.reason);
    put(name, metric->value, metric->reason);
  };
  measured("reference_volume_ratio", own ? &own->volume_ratio : nullptr);
  measured("reference_self_intersections", own ? &own->self_intersections : nullptr);
  measured("reference_joint_min_distance_ratio", own ? &own->joint_min_distance_ratio : nullptr);
  const std::string not_solved = reference.reason.empty()
                                     ? "this kind of reference is not solved (no solver figures)"
                                     : reference.reason;
  put("reference_iterations", reference.iterations, not_solved);
  put("reference_residual", reference.residual, not_solved);
  put("reference_inverted_tets", reference.inverted_tets,
      reference.reason.empty() ? "this kind of reference has no volume mesh" : reference.reason);
}

// What makes two shards parts of the same run: the scenario text, the scenes it expanded
// to, the methods and whether images were rendered.
std::string matrix_fingerprint(const Scenario& scenario, const std::vector<std::string>& methods,
                               const std::vector<const SceneSpec*>& specs, bool render) {
  std::string text = scenario.text;
  text += fmt::format("\nmethods={}\nrender={}\n", fmt::join(methods, ","), render);
  for (const SceneSpec* spec : specs)
    text += fmt::format("scene={} rig={} animation={}\n", spec->name, spec->rig_path.string(),
                        spec->rig_animation);
  return fingerprint(text);
}

}  // namespace

std::vector<WorkUnit> matrix_units(const Scenario& scenario, const RunOptions& options) {
  const std::vector<std::string> methods = selected_methods(scenario, options);
  std::vector<WorkUnit> units;
  for (const SceneSpec* spec : selected_scenes(scenario, options)) {
    Scene scene;
    std::vector<std::string> animations;
    try {
      scene = build_scene(*spec);
      animations = animation_names(*spec, scene);
    } catch (const InputError&) {
      if (spec->library.empty()) throw;
      continue;  // a failed scene of the library: no units
    }
    for (const std::string& name : animations) {
      const Animation* animation = scene.find_animation(name);
      if (!animation)
        throw InputError(fmt::format("scene '{}': no animation named '{}'", spec->name, name));
      for (const std::string& method : methods)
        units.push_back({scene.name, method, name, scene.rig.bind_mesh.vertex_count(),
                         animation->frames.size()});
    }
  }
  return units;
}

Report run_matrix(const Scenario& scenario, const RunOptions& options, Progress& progress) {
  const Clock::time_point run_start = Clock::now();
  const std::vector<std::string> methods = selected_methods(scenario, options);
  const std::vector<const SceneSpec*> specs = selected_scenes(scenario, options);
  Report report;
  report.scenario_name = scenario.name;
  report.scenario_source = scenario.source;
  report.scenario_text = scenario.text;
  StageTimes& times = report.times;
  const validators::ReferenceCache cache(
      scenario.reference.kind == "elastic" ? options.reference_cache : std::filesystem::path());
  report.reference_cache.folder = cache.folder().string();

  // Every run-wide warning goes through here, with where it came from: a shard's manifest
  // keeps the source, so that `merge` counts what two shards both did (build a scene) once.
  const auto add_warning = [&](const std::string& scene, const std::string& source,
                               const std::string& key, std::size_t count) {
    report.warnings[key] += count;
    if (options.shard_manifest)
      options.shard_manifest->warning_sources[scene][source][key] += count;
  };

  // Build the scenes first: bad input fails before any long computation, the units of the
  // matrix (and a shard's part of them) and the progress total are known.
  std::vector<Scene> scenes;
  std::vector<WarningLog> import_warnings(specs.size());
  std::vector<WorkUnit> units;          // in report order: scene, animation, method
  std::vector<const SceneSpec*> built;  // the scenes that could be built, as `scenes`
  for (std::size_t s = 0; s < specs.size(); ++s) {
    const SceneSpec* spec = specs[s];
    // A library's rig that cannot be read is a failed scene; the others run. A scene named
    // on its own fails the run instead (the scenario is wrong).
    std::vector<std::string> animations;
    try {
      WarningLog warnings;
      Scene scene = build_scene(*spec, &warnings);
      animations = animation_names(*spec, scene);
      scenes.push_back(std::move(scene));
      import_warnings[built.size()] = warnings;
      built.push_back(spec);
    } catch (const InputError& error) {
      if (spec->library.empty()) throw;
      report.failed_scenes.push_back({spec->name, spec->rig_path.string(), error.what()});
      continue;
    }
    for (const std::string& name : animations) {
      const Animation* animation = scenes.back().find_animation(name);
      if (!animation)
        throw InputError(fmt::format("scene '{}': no animation named '{}'", spec->name, name));
      for (const std::string& method : methods)
        units.push_back({scenes.back().name, method, name,
                         scenes.back().rig.bind_mesh.vertex_count(), animation->frames.size()});
    }
  }
  std::set<std::string> selected;  // unit keys this run computes
  if (options.shard) {
    if (!options.shard_manifest)
      throw std::invalid_argument("run_matrix: a shard run needs a shard manifest");
    assign_shards(units, options.shard->count);
    ShardManifest& manifest = *options.shard_manifest;
    manifest.index = options.shard->index;
    manifest.count = options.shard->count;
    manifest.scenario_hash = matrix_fingerprint(scenario, methods, specs, options.render);
    manifest.render = options.render;
    manifest.methods = methods;
    manifest.views = scenario.images.views;
    manifest.units = units;
    report.shard = ShardMark{manifest.index, manifest.count, manifest.scenario_hash};
  }
  std::size_t total_steps = 0;
  for (const WorkUnit& unit : units) {
    if (options.shard && unit.shard != options.shard->index) continue;
    selected.insert(unit.key());
    total_steps += unit.frames * (2 + (options.render ? 1 : 0));
  }
  // The reference step of each scene and animation a run computes.
  std::set<std::string> selected_animations;
  for (const WorkUnit& unit : units)
    if (selected.count(unit.key()) &&
        selected_animations.insert(unit.scene + "/" + unit.animation).second)
      total_steps += unit.frames;
  progress.begin(total_steps);
  // "" before the first viewer, "ok" once its scripts are in the folder, else why not.
  std::string viewer_scripts;
  const auto is_selected = [&](const std::string& scene, const std::string& method,
                               const std::string& animation) {
    return selected.count(scene + "/" + method + "/" + animation) > 0;
  };

  for (std::size_t s = 0; s < built.size(); ++s) {
    const SceneSpec& spec = *built[s];
    const Scene& scene = scenes[s];
    const Rig& rig = scene.rig;
    // The methods of this scene that the run computes (all of them, unless it is a shard).
    std::vector<std::string> scene_methods;
    for (const std::string& method : methods)
      for (const WorkUnit& unit : units)
        if (unit.scene == scene.name && unit.method == method &&
            is_selected(unit.scene, unit.method, unit.animation)) {
          scene_methods.push_back(method);
          break;
        }
    if (scene_methods.empty()) continue;  // another shard's scene
    for (const auto& [kind, count] : import_warnings[s].counts())
      add_warning(scene.name, "import", kind, count);
    std::unique_ptr<validators::FrameValidator> validator;
    throw_if_interrupted();
    // Builds nothing yet (the solver is set up on the first cache miss); "meshes" are read
    // here, so a bad file fails before any long computation.
    detail::ReferenceProvider provider(scene, scenario, cache);
    {
      StageTimer timer(times.validate_s);
      validator = std::make_unique<validators::FrameValidator>(rig);
      for (const auto& [kind, count] : validator->bind_warnings().counts())
        add_warning(scene.name, "bind", fmt::format("{}/{}", scene.name, kind), count);
    }
    const ReferenceShapeFunction reference = [&](const Pose& pose) {
      StageTimer timer(times.reference_s);
      return provider.shape(pose);
    };

    // Methods bind once per scene (binding is part of the deform stage).
    // The reference's warnings of each call, without those of building its solver (which
    // happens once, in whichever call needs it first).
    const auto add_reference_warnings =
        [&](const std::string& source, const std::map<std::string, std::size_t>& before,
            const std::map<std::string, std::size_t>& build_before) {
          for (const auto& [kind, count] : provider.warnings().counts()) {
            const std::size_t build = provider.build_warnings().count(kind) -
                                      (build_before.count(kind) ? build_before.at(kind) : 0);
            const std::size_t earlier = before.count(kind) ? before.at(kind) : 0;
            if (count > earlier + build)
              add_warning(scene.name, source, fmt::format("{}/{}", scene.name, kind),
                          count - earlier - build);
          }
        };
    std::map<std::string, MethodInstance> instances;
    for (const std::string& method : scene_methods) {
      throw_if_interrupted();
      // Binding solves the sample shapes; that time belongs to the reference stage only.
      const double reference_before = times.reference_s;
      const auto warnings_before = provider.warnings().counts();
      const auto build_before = provider.build_warnings().counts();
      const Clock::time_point start = Clock::now();
      instances.emplace(method, make_method(method, scene, scenario, reference));
      times.deform_s += seconds_since(start) - (times.reference_s - reference_before);
      add_reference_warnings("sample:" + method, warnings_before, build_before);
    }

    for (const std::string& animation_name : animation_names(spec, scene)) {
      const Animation& animation = *scene.find_animation(animation_name);
      const std::size_t frame_count = animation.frames.size();
      const std::string where = fmt::format("{}/{}", scene.name, animation_name);
      std::vector<std::string> run_methods;  // those of this animation the run computes
      for (const std::string& method : scene_methods)
        if (is_selected(scene.name, method, animation_name)) run_methods.push_back(method);
      if (run_methods.empty()) continue;

      // Reference shapes of every frame, in order (the elastic solve warm-starts each frame
      // from the previous one; the disk cache keys on the whole sequence).
      std::vector<std::vector<Vec3>> references(frame_count);
      std::vector<FrameRecord> reference_records(frame_count);
      std::vector<detail::ReferenceFrame> solved;
      {
        StageTimer timer(times.reference_s);
        // Solved as one sequence (not frame by frame): a fault a test injects into a frame's
        // reference stage fails that frame only, after the sequence is solved.
        const auto warnings_before = provider.warnings().counts();
        const auto build_before = provider.build_warnings().counts();
        solved = provider.frames(animation);
        add_reference_warnings("animation:" + animation_name, warnings_before, build_before);
        for (std::size_t f = 0; f < frame_count; ++f)
          guard_stage(reference_records[f], FrameStage::kReference, [&] {
            enter_stage(options, {scene.name, animation_name, "", f, FrameStage::kReference});
          });
        for (std::size_t f = 0; f < frame_count; ++f) {
          references[f] = solved[f].positions;
          progress.step(fmt::format("{} frame {}/{} reference", where, f + 1, frame_count));
        }
      }
      {
        // The reference's own figures are reported beside the methods'.
        StageTimer timer(times.validate_s);
        // Measuring the reference belongs to its stage: a frame whose reference cannot be
        // measured fails for every method.
        tbb::parallel_for(std::size_t{0}, frame_count, [&](std::size_t f) {
          FrameRecord& record = reference_records[f];
          guard_stage(record, FrameStage::kReference, [&] {
            if (references[f].empty()) return add_reference_metrics(solved[f], nullptr, record);
            const validators::FrameMetrics own =
                validator->measure(animation.frames[f].pose, references[f]);
            add_reference_metrics(solved[f], &own, record);
          });
        });
      }

      std::vector<MethodFrames> runs(run_methods.size());
      for (std::size_t m = 0; m < run_methods.size(); ++m) {
        MethodFrames& run = runs[m];
        run.method = run_methods[m];
        const MethodInstance& instance = instances.at(run.method);
        RunRecord& record = run.record;
        record.scene = scene.name;
        record.method = run.method;
        record.animation = animation_name;
        record.vertex_count = rig.bind_mesh.vertex_count();
        record.triangle_count = rig.bind_mesh.triangle_count();
        record.sample_vertices = instance.sample_vertices;
        for (const auto& [kind, count] : instance.deformer->warnings().counts())
          record.warnings[kind] += count;
        for (const auto& [kind, count] : instance.warnings.counts()) record.warnings[kind] += count;
        run.positions.assign(frame_count, std::vector<Vec3>(rig.bind_mesh.vertex_count()));
        record.frames.resize(frame_count);
        std::size_t non_finite_frames = 0;
        for (std::size_t f = 0; f < frame_count; ++f) {
          FrameRecord& frame = record.frames[f];
          frame = reference_records[f];
          frame.index = static_cast<int>(f);
          frame.angle_deg = animation.frames[f].angle_deg;
          frame.time_s = animation.frames[f].time_s;
          guard_stage(frame, FrameStage::kDeform, [&] {
            enter_stage(options, {scene.name, animation_name, run.method, f, FrameStage::kDeform});
            const Clock::time_point start = Clock::now();
            instance.deformer->deform(animation.frames[f].pose, run.positions[f]);
            const double elapsed = seconds_since(start);
            frame.frame_ms = 1000.0 * elapsed;
            times.deform_s += elapsed;
            bool finite = true;
            for (const Vec3& p : run.positions[f]) finite = finite && p.allFinite();
            frame.metrics["non_finite_vertices"] = finite ? 0.0 : 1.0;
            if (!finite) ++non_finite_frames;
          });
          progress.step(
              fmt::format("{}/{} frame {}/{} deform", where, run.method, f + 1, frame_count));
        }
        if (non_finite_frames) record.warnings["non_finite_frames"] += non_finite_frames;

        {
          StageTimer timer(times.validate_s);
          run.metrics.resize(frame_count);
          tbb::parallel_for(std::size_t{0}, frame_count, [&](std::size_t f) {
            guard_stage(record.frames[f], FrameStage::kValidate, [&] {
              enter_stage(options,
                          {scene.name, animation_name, run.method, f, FrameStage::kValidate});
              run.metrics[f] =
                  validator->measure(animation.frames[f].pose, run.positions[f], references[f]);
            });
          });
          for (std::size_t f = 0; f < frame_count; ++f) {
            if (record.frames[f].failed()) continue;
            detail::add_frame_metrics(run.metrics[f], record.frames[f]);
            if (references[f].empty() && !solved[f].reason.empty())
              for (const char* name :
                   {"rms_to_reference", "max_to_reference", "hausdorff_to_reference"})
                record.frames[f].null_reasons[name] = solved[f].reason;
            for (const auto& [kind, count] : run.metrics[f].warnings.counts())
              record.warnings[kind] += count;
          }
        }
        for (std::size_t f = 0; f < frame_count; ++f)
          progress.step(
              fmt::format("{}/{} frame {}/{} validate", where, run.method, f + 1, frame_count));
      }

      if (options.render) {
        // Framed on the reference shapes, not on the methods' output (else LBS's frames).
        std::vector<std::vector<Vec3>> lbs_frames;
        const Eigen::AlignedBox3d bounds =
            detail::animation_box(rig, animation, references, lbs_frames);
        render::MeshRenderer renderer(rig.bind_mesh, scene.name);
        render::RenderOptions render_options;
        // Sheets show a few frames spread over the animation (the frames section lists all),
        // and the reference as a row of its own, beside the methods.
        const std::vector<std::size_t> columns = sheet_columns(frame_count);
        std::vector<std::string> column_labels;  // per frame
        std::vector<double> angles;
        const bool clip = is_clip(animation);
        for (const Frame& frame : animation.frames) {
          column_labels.push_back(frame_label(frame.angle_deg, frame.time_s, clip));
          angles.push_back(frame.angle_deg);
        }
        std::vector<std::string> reference_captions(frame_count);
        for (std::size_t f = 0; f < frame_count; ++f)
          reference_captions[f] = detail::reference_caption(reference_records[f]);
        if (options.shard_manifest) {
          options.shard_manifest->column_labels[where] = column_labels;
          options.shard_manifest->reference_captions[where] = reference_captions;
        }
        for (const std::string& view_name : scenario.images.views) {
          const render::View view = render::parse_view(view_name);
          // The picture takes the aspect of the animation's box: no bands of background.
          const render::ImageSize size = render::fitted_image_size(
              view, bounds, scenario.images.width, scenario.images.height);
          render_options.width = size.width;
          render_options.height = size.height;
          const render::Camera camera =
              render::frame_camera(view, bounds, size.width, size.height,
                                   /*orthographic=*/true, detail::kFramingMargin);
          // Per method and frame (empty: no picture, the frame failed).
          std::vector<std::vector<render::Image>> thumbnails(
              runs.size(), std::vector<render::Image>(frame_count));
          for (std::size_t m = 0; m < runs.size(); ++m) {
            MethodFrames& run = runs[m];
            for (std::size_t f = 0; f < frame_count; ++f) {
              FrameRecord& record = run.record.frames[f];
              guard_stage(record, FrameStage::kRender, [&] {
                enter_stage(options,
                            {scene.name, animation_name, run.method, f, FrameStage::kRender});
                render::Overlay overlay;
                overlay.highlighted_faces = run.metrics[f].self_intersecting_faces;
                render::Image image;
                {
                  StageTimer timer(times.render_s);
                  renderer.update(run.positions[f]);
                  image = renderer.render(camera, render_options, overlay);
                }
                const std::string relative = image_path(scene.name, animation_name, run.method,
                                                        view_name, static_cast<int>(f));
                {
                  StageTimer timer(times.write_s);
                  render::write_png(image, options.folder / relative);
                }
                StageTimer timer(times.render_s);
                record.images[view_name] = relative;
                thumbnails[m][f] = detail::downscale(image, detail::kThumbnailSize);
                if (options.shard)
                  detail::write_thumbnail(
                      thumbnails[m][f], options.folder / detail::thumbnail_path(
                                                             scene.name, animation_name, run.method,
                                                             view_name, static_cast<int>(f)));
              });
              if (view_name == scenario.images.views.front())
                progress.step(
                    fmt::format("{}/{} frame {}/{} render", where, run.method, f + 1, frame_count));
            }
          }
          // The reference's row: its pictures are files of their own (not frames of a run),
          // in the sheets' columns only.
          std::vector<render::Image> reference_thumbnails(frame_count);
          for (const std::size_t f : columns) {
            if (references[f].empty() || reference_records[f].failed()) continue;
            throw_if_interrupted();
            render::Image image;
            try {
              StageTimer timer(times.render_s);
              renderer.update(references[f]);
              image = renderer.render(camera, render_options);
            } catch (const MeshError&) {
              continue;  // a reference shape that cannot be drawn leaves its cell blank
            }
            {
              StageTimer timer(times.write_s);
              render::write_png(image,
                                options.folder / image_path(scene.name, animation_name, "reference",
                                                            view_name, static_cast<int>(f)));
            }
            StageTimer timer(times.render_s);
            reference_thumbnails[f] = detail::downscale(image, detail::kThumbnailSize);
            if (options.shard)
              detail::write_thumbnail(
                  reference_thumbnails[f],
                  options.folder / detail::thumbnail_path(scene.name, animation_name, "reference",
                                                          view_name, static_cast<int>(f)));
          }
          throw_if_interrupted();
          // A shard lacks the other shards' rows: `merge` writes the sheets.
          if (options.shard) continue;
          StageTimer timer(times.render_s);
          detail::AnimationSheetInput sheets;
          sheets.scene = scene.name;
          sheets.animation = animation_name;
          sheets.view = view_name;
          sheets.methods = methods;
          sheets.columns = columns;
          sheets.column_labels = column_labels;
          sheets.angles_deg = angles;
          sheets.thumbnail = [&](std::size_t m, std::size_t f) -> const render::Image* {
            const render::Image& image =
                m < runs.size() ? thumbnails[m][f] : reference_thumbnails[f];
            return image.empty() ? nullptr : &image;
          };
          sheets.record = [&](std::size_t m, std::size_t f) -> const FrameRecord& {
            return runs[m].record.frames[f];
          };
          sheets.reference_caption = [&](std::size_t f) { return reference_captions[f]; };
          detail::write_animation_sheets(sheets, options.folder, report.contact_sheets);
        }
        // Close-ups of the joint and heat maps on the first view, in the sheets' columns, and
        // the 3D viewer's data; a shard stores its rows for `merge` instead.
        if (!scenario.images.views.empty()) {
          detail::AnimationViewsInput input;
          input.scene = &scene;
          input.animation = &animation;
          input.columns = columns;
          input.column_labels = column_labels;
          input.view_name = scenario.images.views.front();
          input.bounds = bounds;
          input.lbs_frames = &lbs_frames;
          for (const MethodFrames& run : runs) {
            detail::SheetSubject& subject = input.subjects.emplace_back();
            subject.label = run.method;
            subject.positions = &run.positions;
            for (std::size_t f = 0; f < frame_count; ++f) {
              const FrameRecord& record = run.record.frames[f];
              subject.skipped.push_back(record.failed());
              subject.highlighted.push_back(record.failed()
                                                ? std::vector<std::uint32_t>()
                                                : run.metrics[f].self_intersecting_faces);
              subject.captions.push_back(detail::contact_sheet_caption(record));
            }
          }
          detail::SheetSubject& reference_row = input.subjects.emplace_back();
          reference_row.label = "reference";
          reference_row.is_reference = true;
          reference_row.positions = &references;
          for (std::size_t f = 0; f < frame_count; ++f) {
            reference_row.skipped.push_back(references[f].empty() || reference_records[f].failed());
            reference_row.highlighted.emplace_back();
            reference_row.captions.push_back(detail::reference_caption(reference_records[f]));
          }
          if (options.shard) {
            // The methods' positions in the frames the sheets and the viewer of the whole run
            // show; the reference's in every frame (the framing of its close-ups).
            StageTimer timer(times.write_s);
            std::vector<bool> keep(frame_count, false);
            for (const std::size_t f : columns) keep[f] = true;
            for (const std::size_t f : detail::viewer_frames(frame_count, methods.size() + 1,
                                                             rig.bind_mesh.vertex_count(), columns))
              keep[f] = true;
            const std::vector<bool> every(frame_count, true);
            for (const detail::SheetSubject& subject : input.subjects)
              detail::write_sheet_subject(
                  subject, subject.is_reference ? every : keep,
                  options.folder /
                      detail::sheet_subject_path(scene.name, animation_name, subject.label));
          } else {
            detail::SheetViewsTimes view_times;
            detail::write_animation_views(input, renderer, options.folder, viewer_scripts, report,
                                          view_times);
            times.render_s += view_times.render_s;
            times.write_s += view_times.write_s;
          }
        }
      }
      for (MethodFrames& run : runs) {
        null_failed_frames(run.record);
        report.runs.push_back(std::move(run.record));
      }
    }
    for (const auto& [kind, count] : provider.build_warnings().counts())
      add_warning(scene.name, "reference_build", fmt::format("{}/{}", scene.name, kind), count);
    times.reference_mesh_s += provider.cost().mesh_s;
    times.reference_solve_s += provider.cost().solve_s;
    report.reference_cache.hits += provider.cost().cache_hits;
    report.reference_cache.misses += provider.cost().cache_misses;
  }
  progress.finish();
  times.total_s = seconds_since(run_start);
  return report;
}

}  // namespace ccm::reports
