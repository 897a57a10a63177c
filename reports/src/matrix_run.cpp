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
#include <ccm/reports/sheet_columns.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <ccm/validators/reference_cache.hpp>
#include <chrono>
#include <cmath>
#include <set>
#include <tuple>

#include "contact_sheet_builder.hpp"
#include "frame_record_from_metrics.hpp"
#include "reference_provider.hpp"
#include "sheet_views.hpp"
#include "viewer_assets.hpp"
#include "viewer_data.hpp"

namespace ccm::reports {
namespace {

using Clock = std::chrono::steady_clock;

// Contact sheet cells: small enough that a 16-pose sweep of 4 methods stays readable.
constexpr int kThumbnailSize = 160;
// Room around the reference shapes for methods that bulge or fold outside them.
constexpr double kFramingMargin = 0.06;
// Longer side of the close-ups and heat maps (sheet columns only): twice the thumbnail, so the
// thumbnails are box-filtered from 2x2 pixels.
constexpr int kSheetViewSize = 2 * kThumbnailSize;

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

}  // namespace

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

  // Build the scenes first: bad input fails before any long computation, and the progress
  // total is known.
  std::vector<Scene> scenes;
  std::size_t total_steps = 0;
  for (const SceneSpec* spec : specs) {
    WarningLog import_warnings;
    scenes.push_back(build_scene(*spec, &import_warnings));
    for (const auto& [kind, count] : import_warnings.counts()) report.warnings[kind] += count;
    for (const std::string& name : animation_names(*spec, scenes.back())) {
      const Animation* animation = scenes.back().find_animation(name);
      if (!animation)
        throw InputError(fmt::format("scene '{}': no animation named '{}'", spec->name, name));
      total_steps += animation->frames.size() *
                     (1 + 2 * methods.size() + (options.render ? methods.size() : 0));
    }
  }
  progress.begin(total_steps);
  // "" before the first viewer, "ok" once its scripts are in the folder, else why not.
  std::string viewer_scripts;

  for (std::size_t s = 0; s < specs.size(); ++s) {
    const SceneSpec& spec = *specs[s];
    const Scene& scene = scenes[s];
    const Rig& rig = scene.rig;
    std::unique_ptr<validators::FrameValidator> validator;
    throw_if_interrupted();
    // Builds nothing yet (the solver is set up on the first cache miss); "meshes" are read
    // here, so a bad file fails before any long computation.
    detail::ReferenceProvider provider(scene, scenario, cache);
    {
      StageTimer timer(times.validate_s);
      validator = std::make_unique<validators::FrameValidator>(rig);
      for (const auto& [kind, count] : validator->bind_warnings().counts())
        report.warnings[fmt::format("{}/{}", scene.name, kind)] += count;
    }
    const ReferenceShapeFunction reference = [&](const Pose& pose) {
      StageTimer timer(times.reference_s);
      return provider.shape(pose);
    };

    // Methods bind once per scene (binding is part of the deform stage).
    std::vector<MethodInstance> instances;
    for (const std::string& method : methods) {
      throw_if_interrupted();
      // Binding solves the sample shapes; that time belongs to the reference stage only.
      const double reference_before = times.reference_s;
      const Clock::time_point start = Clock::now();
      instances.push_back(make_method(method, scene, scenario, reference));
      times.deform_s += seconds_since(start) - (times.reference_s - reference_before);
    }

    for (const std::string& animation_name : animation_names(spec, scene)) {
      const Animation& animation = *scene.find_animation(animation_name);
      const std::size_t frame_count = animation.frames.size();
      const std::string where = fmt::format("{}/{}", scene.name, animation_name);

      // Reference shapes of every frame, in order (the elastic solve warm-starts each frame
      // from the previous one; the disk cache keys on the whole sequence).
      std::vector<std::vector<Vec3>> references(frame_count);
      std::vector<FrameRecord> reference_records(frame_count);
      std::vector<detail::ReferenceFrame> solved;
      {
        StageTimer timer(times.reference_s);
        // Solved as one sequence (not frame by frame): a fault a test injects into a frame's
        // reference stage fails that frame only, after the sequence is solved.
        solved = provider.frames(animation);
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

      std::vector<MethodFrames> runs(methods.size());
      for (std::size_t m = 0; m < methods.size(); ++m) {
        MethodFrames& run = runs[m];
        run.method = methods[m];
        RunRecord& record = run.record;
        record.scene = scene.name;
        record.method = methods[m];
        record.animation = animation_name;
        record.vertex_count = rig.bind_mesh.vertex_count();
        record.triangle_count = rig.bind_mesh.triangle_count();
        record.sample_vertices = instances[m].sample_vertices;
        for (const auto& [kind, count] : instances[m].deformer->warnings().counts())
          record.warnings[kind] += count;
        for (const auto& [kind, count] : instances[m].warnings.counts())
          record.warnings[kind] += count;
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
            enter_stage(options, {scene.name, animation_name, methods[m], f, FrameStage::kDeform});
            const Clock::time_point start = Clock::now();
            instances[m].deformer->deform(animation.frames[f].pose, run.positions[f]);
            const double elapsed = seconds_since(start);
            frame.frame_ms = 1000.0 * elapsed;
            times.deform_s += elapsed;
            bool finite = true;
            for (const Vec3& p : run.positions[f]) finite = finite && p.allFinite();
            frame.metrics["non_finite_vertices"] = finite ? 0.0 : 1.0;
            if (!finite) ++non_finite_frames;
          });
          progress.step(
              fmt::format("{}/{} frame {}/{} deform", where, methods[m], f + 1, frame_count));
        }
        if (non_finite_frames) record.warnings["non_finite_frames"] += non_finite_frames;

        {
          StageTimer timer(times.validate_s);
          run.metrics.resize(frame_count);
          tbb::parallel_for(std::size_t{0}, frame_count, [&](std::size_t f) {
            guard_stage(record.frames[f], FrameStage::kValidate, [&] {
              enter_stage(options,
                          {scene.name, animation_name, methods[m], f, FrameStage::kValidate});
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
              fmt::format("{}/{} frame {}/{} validate", where, methods[m], f + 1, frame_count));
      }

      if (options.render) {
        // Framed on the reference shapes, not on the methods' output: a change in one method
        // must not move the camera of the others (their pictures would all "regress").
        Eigen::AlignedBox3d bounds;
        for (const std::vector<Vec3>& frame : references)
          for (const Vec3& p : frame) bounds.extend(p);
        if (bounds.isEmpty())
          for (const Vec3& p : rig.bind_mesh.positions) bounds.extend(p);
        // Without reference shapes, LBS's frames stand in (method-independent as well).
        std::vector<std::vector<Vec3>> lbs_frames;
        for (const Frame& frame : animation.frames) {
          if (!references.front().empty()) break;
          std::vector<Vec3>& lbs = lbs_frames.emplace_back(rig.bind_mesh.vertex_count());
          LinearBlendSkinning(rig).deform(frame.pose, lbs);
          for (const Vec3& p : lbs) bounds.extend(p);
        }
        render::MeshRenderer renderer(rig.bind_mesh, scene.name);
        render::RenderOptions render_options;
        // Sheets show a few frames spread over the animation (the frames section lists all),
        // and the reference as a row of its own, beside the methods.
        const std::vector<std::size_t> columns = sheet_columns(frame_count);
        std::vector<std::string> column_labels;
        std::vector<int> column_of(frame_count, -1);
        const bool clip = is_clip(animation);
        for (std::size_t c = 0; c < columns.size(); ++c) {
          const Frame& frame = animation.frames[columns[c]];
          column_labels.push_back(frame_label(frame.angle_deg, frame.time_s, clip));
          column_of[columns[c]] = static_cast<int>(c);
        }
        std::vector<std::string> sheet_rows = methods;
        sheet_rows.push_back("reference");
        for (const std::string& view_name : scenario.images.views) {
          const render::View view = render::parse_view(view_name);
          // The picture takes the aspect of the animation's box: no bands of background.
          const render::ImageSize size = render::fitted_image_size(
              view, bounds, scenario.images.width, scenario.images.height);
          render_options.width = size.width;
          render_options.height = size.height;
          const render::Camera camera = render::frame_camera(view, bounds, size.width, size.height,
                                                             /*orthographic=*/true, kFramingMargin);
          detail::ContactSheetBuilder sheet(
              fmt::format("{} / {} / {}", scene.name, animation_name, view_name), sheet_rows,
              column_labels, kThumbnailSize);
          // The paper's figures, on the side view of a bend: Fig. 2 compares LBS, PSD and CCM
          // across the bend; Fig. 3 is CCM alone (its biceps bulge). Every 30 degrees, as far
          // as the sweep has such frames.
          const bool paper_figures = animation_name == "bend" && view_name == "side";
          std::vector<std::size_t> figure_frames;
          std::vector<std::string> figure_labels;
          for (std::size_t f = 0; f < frame_count; ++f) {
            const double a = animation.frames[f].angle_deg;
            if (std::abs(a / 30.0 - std::round(a / 30.0)) < 1e-9) {
              figure_frames.push_back(f);
              figure_labels.push_back(frame_label(a, animation.frames[f].time_s, clip));
            }
          }
          const auto figure_row = [&](const std::vector<std::string>& rows,
                                      const std::string& method) {
            const auto it = std::find(rows.begin(), rows.end(), method);
            return it == rows.end() ? -1 : static_cast<int>(it - rows.begin());
          };
          std::vector<std::string> fig2_rows, fig3_rows;
          for (const char* wanted : {"lbs", "psd", "ccm"})
            if (std::find(methods.begin(), methods.end(), wanted) != methods.end())
              fig2_rows.push_back(wanted);
          // Fig. 2 is without bulging (CCM's default); Fig. 3 shows the bulge when the run
          // has ccm_bulge, else plain CCM.
          for (const char* wanted : {"ccm_bulge", "ccm"})
            if (fig3_rows.empty() &&
                std::find(methods.begin(), methods.end(), wanted) != methods.end())
              fig3_rows.push_back(wanted);
          detail::ContactSheetBuilder fig2(
              fmt::format("{}: the paper's Fig. 2 (LBS | PSD | CCM, side view)", scene.name),
              fig2_rows, figure_labels, kThumbnailSize);
          detail::ContactSheetBuilder fig3(
              fmt::format("{}: the paper's Fig. 3 (CCM with the biceps bulge)", scene.name),
              fig3_rows, figure_labels, kThumbnailSize);
          for (std::size_t m = 0; m < runs.size(); ++m) {
            MethodFrames& run = runs[m];
            for (std::size_t f = 0; f < frame_count; ++f) {
              FrameRecord& record = run.record.frames[f];
              // A failed frame leaves its contact sheet cells blank.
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
                if (column_of[f] >= 0)
                  sheet.add(m, static_cast<std::size_t>(column_of[f]), image, record);
                const auto column = std::find(figure_frames.begin(), figure_frames.end(), f);
                if (paper_figures && column != figure_frames.end()) {
                  const auto c = static_cast<std::size_t>(column - figure_frames.begin());
                  if (const int r = figure_row(fig2_rows, run.method); r >= 0)
                    fig2.add(static_cast<std::size_t>(r), c, image, record);
                  if (const int r = figure_row(fig3_rows, run.method); r >= 0)
                    fig3.add(static_cast<std::size_t>(r), c, image, record);
                }
              });
              if (view_name == scenario.images.views.front())
                progress.step(
                    fmt::format("{}/{} frame {}/{} render", where, run.method, f + 1, frame_count));
            }
          }
          // The reference's row: its pictures are files of their own (not frames of a run).
          for (std::size_t c = 0; c < columns.size(); ++c) {
            const std::size_t f = columns[c];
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
            sheet.add(sheet_rows.size() - 1, c, image,
                      detail::reference_caption(reference_records[f]));
          }
          const std::string sheet_path = fmt::format("images/{}/{}/contact_sheet_{}.png",
                                                     scene.name, animation_name, view_name);
          throw_if_interrupted();
          // A sheet whose every frame failed has nothing to show (and none is listed).
          if (!sheet.empty()) {
            StageTimer timer(times.render_s);
            sheet.write(options.folder / sheet_path);
            report.contact_sheets.push_back({scene.name, animation_name, view_name, sheet_path});
          }
          if (paper_figures && !figure_frames.empty()) {
            for (const auto& [builder, rows, name] :
                 {std::tuple{&fig2, &fig2_rows, "paper_fig2"},
                  std::tuple{&fig3, &fig3_rows, "paper_fig3"}}) {
              if (rows->empty() || builder->empty()) continue;
              const std::string path = fmt::format("images/{}/{}/{}_{}.png", scene.name,
                                                   animation_name, name, view_name);
              {
                StageTimer timer(times.render_s);
                builder->write(options.folder / path);
              }
              report.contact_sheets.push_back(
                  {scene.name, animation_name, fmt::format("{} {}", name, view_name), path});
            }
          }
        }
        // Close-ups of the joint and heat maps, on the first view, in the sheets' columns.
        if (!scenario.images.views.empty()) {
          detail::SheetViewsInput input;
          input.scene = &scene;
          input.animation = &animation;
          input.references = &references;
          input.framing = references.front().empty() ? &lbs_frames : &references;
          input.columns = columns;
          input.column_labels = column_labels;
          input.view_name = scenario.images.views.front();
          input.view = render::parse_view(input.view_name);
          input.full_bounds = bounds;
          input.max_size = kSheetViewSize;
          input.thumbnail_size = kThumbnailSize;
          input.margin = kFramingMargin;
          input.folder = options.folder;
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
          detail::SheetViewsTimes view_times;
          for (ContactSheetRecord& record : detail::render_sheet_views(input, renderer, view_times))
            report.contact_sheets.push_back(std::move(record));
          times.render_s += view_times.render_s;
          times.write_s += view_times.write_s;

          // The 3D viewer's data: every frame, or the sheets' columns for a very large rig.
          StageTimer timer(times.write_s);
          if (viewer_scripts.empty()) {
            const std::string why_not = detail::install_viewer_scripts(options.folder);
            viewer_scripts = why_not.empty() ? "ok" : why_not;
          }
          if (viewer_scripts == "ok") {
            std::vector<std::size_t> shown = columns;
            if (frame_count * input.subjects.size() * rig.bind_mesh.vertex_count() * 3 <=
                detail::kViewerFullValueLimit) {
              shown.resize(frame_count);
              for (std::size_t f = 0; f < frame_count; ++f) shown[f] = f;
            }
            std::vector<std::string> labels;
            for (std::size_t f : shown)
              labels.push_back(
                  frame_label(animation.frames[f].angle_deg, animation.frames[f].time_s, clip));
            const std::string path =
                fmt::format("viewer/data/{}_{}.js", scene.name, animation_name);
            detail::write_viewer_data(options.folder / path,
                                      fmt::format("{}/{}", scene.name, animation_name),
                                      rig.bind_mesh, input.subjects, shown, labels);
            report.viewers.push_back({scene.name, animation_name, path});
          } else {
            ++report.warnings["viewer_without_three_js"];
          }
        }
      }
      for (MethodFrames& run : runs) {
        null_failed_frames(run.record);
        report.runs.push_back(std::move(run.record));
      }
    }
    for (const auto& [kind, count] : provider.warnings().counts())
      report.warnings[fmt::format("{}/{}", scene.name, kind)] += count;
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
