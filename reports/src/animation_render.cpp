// The render step of one animation. One camera per view, framed on the reference shapes and
// shared by every method and frame, so pictures differ only where the meshes differ.
#include <fmt/format.h>

#include <ccm/core/errors.hpp>
#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <ccm/reports/frame_label.hpp>
#include <ccm/reports/sheet_columns.hpp>

#include "animation_sheets.hpp"
#include "background_writes.hpp"
#include "contact_sheet_builder.hpp"
#include "frame_stages.hpp"
#include "matrix_steps.hpp"
#include "sheet_views.hpp"
#include "thumbnail_file.hpp"

namespace ccm::reports::detail {
namespace {

std::string image_path(const std::string& scene, const std::string& animation,
                       const std::string& method, const std::string& view, int frame) {
  return fmt::format("images/{}/{}/{}/{}_{:03d}.png", scene, animation, method, view, frame);
}

// One animation's pictures: what every view draws with, and its sheets' layout.
struct AnimationPictures {
  AnimationPictures(const Scene& scene, const Animation& animation,
                    const AnimationReferences& references, std::vector<MethodFrames>& runs,
                    const std::vector<std::string>& methods)
      : scene(scene), animation(animation), references(references), runs(runs), methods(methods) {}

  const Scene& scene;
  const Animation& animation;
  const AnimationReferences& references;
  std::vector<MethodFrames>& runs;
  const std::vector<std::string>& methods;
  std::vector<std::vector<Vec3>> lbs_frames;  // animation_box's
  Eigen::AlignedBox3d bounds;
  // Sheets show a few frames spread over the animation (the frames section lists all), and
  // the reference as a row of its own, beside the methods.
  std::vector<std::size_t> columns;
  std::vector<std::string> column_labels;       // per frame
  std::vector<double> angles;                   // per frame
  std::vector<std::string> reference_captions;  // per frame

  std::size_t frame_count() const { return animation.frames.size(); }
};

// One view's camera and picture size.
struct ViewCamera {
  std::string name;
  render::Camera camera;
  render::RenderOptions options;
};

ViewCamera view_camera(const std::string& view_name, const Scenario& scenario,
                       const Eigen::AlignedBox3d& bounds) {
  const render::View view = render::parse_view(view_name);
  // The picture takes the aspect of the animation's box: no bands of background.
  const render::ImageSize size =
      render::fitted_image_size(view, bounds, scenario.images.width, scenario.images.height);
  ViewCamera result{view_name, {}, {}};
  result.options.width = size.width;
  result.options.height = size.height;
  result.camera = render::frame_camera(view, bounds, size.width, size.height,
                                       /*orthographic=*/true, kFramingMargin);
  return result;
}

// Every frame of every method in one view: its picture file and thumbnail (per method and
// frame; empty: no picture, the frame failed).
// A frame's picture on its way to disk.
struct FrameWrite {
  std::size_t method;
  std::size_t frame;
  std::size_t ticket;
};

std::vector<std::vector<render::Image>> render_method_frames(RunState& state,
                                                             AnimationPictures& pictures,
                                                             render::MeshRenderer& renderer,
                                                             const ViewCamera& view,
                                                             BackgroundWrites& writes) {
  const RunOptions& options = state.options;
  StageTimes& times = state.report.times;
  const std::string& scene = pictures.scene.name;
  const std::string& animation = pictures.animation.name;
  const std::size_t frame_count = pictures.frame_count();
  std::vector<std::vector<render::Image>> thumbnails(pictures.runs.size(),
                                                     std::vector<render::Image>(frame_count));
  std::vector<FrameWrite> tickets;
  for (std::size_t m = 0; m < pictures.runs.size(); ++m) {
    MethodFrames& run = pictures.runs[m];
    for (std::size_t f = 0; f < frame_count; ++f) {
      FrameRecord& record = run.record.frames[f];
      guard_stage(record, FrameStage::kRender, [&] {
        enter_stage(options, {scene, animation, run.method, f, FrameStage::kRender});
        render::Overlay overlay;
        overlay.highlighted_faces = run.metrics[f].self_intersecting_faces;
        render::Image image;
        {
          StageTimer timer(times.render_s);
          renderer.update(run.positions[f]);
          image = renderer.render(view.camera, view.options, overlay);
        }
        const std::string relative =
            image_path(scene, animation, run.method, view.name, static_cast<int>(f));
        {
          StageTimer timer(times.render_s);
          thumbnails[m][f] = downscale(image, kThumbnailSize);
          if (options.shard)
            write_thumbnail(thumbnails[m][f],
                            options.folder / thumbnail_path(scene, animation, run.method, view.name,
                                                            static_cast<int>(f)));
        }
        record.images[view.name] = relative;
        tickets.push_back({m, f, writes.png(std::move(image), options.folder / relative)});
      });
      if (view.name == state.scenario.images.views.front())
        state.progress.step(fmt::format("{}/{}/{} frame {}/{} render", scene, animation, run.method,
                                        f + 1, frame_count));
    }
  }
  // A picture that cannot be written fails its frame, as if written inline: no image in the
  // record, no thumbnail in the sheets.
  std::map<std::size_t, std::exception_ptr> failures = writes.wait();
  for (const FrameWrite& write : tickets) {
    const auto failure = failures.find(write.ticket);
    if (failure == failures.end()) continue;
    FrameRecord& record = pictures.runs[write.method].record.frames[write.frame];
    record.images.erase(view.name);
    thumbnails[write.method][write.frame] = render::Image();
    guard_stage(record, FrameStage::kRender, [&] { std::rethrow_exception(failure->second); });
    failures.erase(failure);
  }
  // What is left was queued before (the previous view's sheets): not a frame's, it fails
  // the run, as it would have inline.
  if (!failures.empty()) std::rethrow_exception(failures.begin()->second);
  return thumbnails;
}

// The reference's row in one view: its pictures are files of their own (not frames of a
// run), in the sheets' columns only. A reference shape that cannot be drawn leaves its cell
// blank.
std::vector<render::Image> render_reference_row(RunState& state, const AnimationPictures& pictures,
                                                render::MeshRenderer& renderer,
                                                const ViewCamera& view, BackgroundWrites& writes) {
  const RunOptions& options = state.options;
  StageTimes& times = state.report.times;
  const std::string& scene = pictures.scene.name;
  const std::string& animation = pictures.animation.name;
  std::vector<render::Image> thumbnails(pictures.frame_count());
  for (const std::size_t f : pictures.columns) {
    if (pictures.references.positions[f].empty() || pictures.references.records[f].failed())
      continue;
    throw_if_interrupted();
    render::Image image;
    try {
      StageTimer timer(times.render_s);
      renderer.update(pictures.references.positions[f]);
      image = renderer.render(view.camera, view.options);
    } catch (const MeshError&) {
      continue;
    }
    {
      StageTimer timer(times.render_s);
      thumbnails[f] = downscale(image, kThumbnailSize);
      if (options.shard)
        write_thumbnail(thumbnails[f],
                        options.folder / thumbnail_path(scene, animation, "reference", view.name,
                                                        static_cast<int>(f)));
    }
    writes.png(std::move(image), options.folder / image_path(scene, animation, "reference",
                                                             view.name, static_cast<int>(f)));
  }
  // The reference's pictures are not a frame's: one that cannot be written fails the run.
  writes.rethrow_first();
  return thumbnails;
}

void write_view_sheets(RunState& state, const AnimationPictures& pictures,
                       const std::string& view_name,
                       const std::vector<std::vector<render::Image>>& thumbnails,
                       const std::vector<render::Image>& reference_thumbnails,
                       BackgroundWrites& writes) {
  // Assembling is rendering; handing the sheets over is writes.caller_seconds()'s.
  const double handed_over = writes.caller_seconds();
  const Clock::time_point start = Clock::now();
  AnimationSheetInput sheets;
  sheets.scene = pictures.scene.name;
  sheets.animation = pictures.animation.name;
  sheets.view = view_name;
  sheets.methods = pictures.methods;
  sheets.columns = pictures.columns;
  sheets.column_labels = pictures.column_labels;
  sheets.angles_deg = pictures.angles;
  sheets.thumbnail = [&](std::size_t m, std::size_t f) -> const render::Image* {
    const render::Image& image =
        m < pictures.runs.size() ? thumbnails[m][f] : reference_thumbnails[f];
    return image.empty() ? nullptr : &image;
  };
  sheets.record = [&](std::size_t m, std::size_t f) -> const FrameRecord& {
    return pictures.runs[m].record.frames[f];
  };
  sheets.reference_caption = [&](std::size_t f) { return pictures.reference_captions[f]; };
  write_animation_sheets(sheets, state.options.folder, state.report.contact_sheets, writes);
  state.report.times.render_s += seconds_since(start) - (writes.caller_seconds() - handed_over);
}

// The rows of the close-ups, heat maps and 3D viewer: the methods, then the reference.
AnimationViewsInput views_input(const AnimationPictures& pictures, const std::string& view_name) {
  const std::size_t frame_count = pictures.frame_count();
  AnimationViewsInput input;
  input.scene = &pictures.scene;
  input.animation = &pictures.animation;
  input.columns = pictures.columns;
  input.column_labels = pictures.column_labels;
  input.view_name = view_name;
  input.bounds = pictures.bounds;
  input.lbs_frames = &pictures.lbs_frames;
  for (const MethodFrames& run : pictures.runs) {
    SheetSubject& subject = input.subjects.emplace_back();
    subject.label = run.method;
    subject.positions = &run.positions;
    for (std::size_t f = 0; f < frame_count; ++f) {
      const FrameRecord& record = run.record.frames[f];
      subject.skipped.push_back(record.failed());
      subject.highlighted.push_back(record.failed() ? std::vector<std::uint32_t>()
                                                    : run.metrics[f].self_intersecting_faces);
      subject.captions.push_back(contact_sheet_caption(record));
    }
  }
  SheetSubject& reference_row = input.subjects.emplace_back();
  reference_row.label = "reference";
  reference_row.is_reference = true;
  reference_row.positions = &pictures.references.positions;
  for (std::size_t f = 0; f < frame_count; ++f) {
    reference_row.skipped.push_back(pictures.references.positions[f].empty() ||
                                    pictures.references.records[f].failed());
    reference_row.highlighted.emplace_back();
    reference_row.captions.push_back(reference_caption(pictures.references.records[f]));
  }
  return input;
}

// A shard's rows for `merge`: the methods' positions in the frames the sheets and the viewer
// of the whole run show; the reference's in every frame (the framing of its close-ups).
void write_shard_subjects(RunState& state, const AnimationPictures& pictures,
                          const AnimationViewsInput& input) {
  StageTimer timer(state.report.times.write_s);
  const std::size_t frame_count = pictures.frame_count();
  std::vector<bool> keep(frame_count, false);
  for (const std::size_t f : pictures.columns) keep[f] = true;
  for (const std::size_t f :
       viewer_frames(frame_count, pictures.methods.size() + 1,
                     pictures.scene.rig.bind_mesh.vertex_count(), pictures.columns))
    keep[f] = true;
  const std::vector<bool> every(frame_count, true);
  for (const SheetSubject& subject : input.subjects)
    write_sheet_subject(
        subject, subject.is_reference ? every : keep,
        state.options.folder /
            sheet_subject_path(pictures.scene.name, pictures.animation.name, subject.label));
}

}  // namespace

void render_animation(RunState& state, const Scene& scene, const Animation& animation,
                      const AnimationReferences& references, std::vector<MethodFrames>& runs,
                      const std::vector<std::string>& methods) {
  const Scenario& scenario = state.scenario;
  const std::size_t frame_count = animation.frames.size();
  AnimationPictures pictures(scene, animation, references, runs, methods);
  // Framed on the reference shapes, not on the methods' output (else LBS's frames).
  pictures.bounds = animation_box(scene.rig, animation, references.positions, pictures.lbs_frames);
  render::MeshRenderer renderer(scene.rig.bind_mesh, scene.name);
  pictures.columns = sheet_columns(frame_count);
  const bool clip = is_clip(animation);
  for (const Frame& frame : animation.frames) {
    pictures.column_labels.push_back(frame_label(frame.angle_deg, frame.time_s, clip));
    pictures.angles.push_back(frame.angle_deg);
  }
  pictures.reference_captions.resize(frame_count);
  for (std::size_t f = 0; f < frame_count; ++f)
    pictures.reference_captions[f] = reference_caption(references.records[f]);
  if (state.options.shard_manifest) {
    const std::string where = fmt::format("{}/{}", scene.name, animation.name);
    state.options.shard_manifest->column_labels[where] = pictures.column_labels;
    state.options.shard_manifest->reference_captions[where] = pictures.reference_captions;
  }
  // Every picture is encoded and written on TBB tasks while the next is rendered; the step
  // waits for them before it returns (the runs' positions, which the viewer's data reads, live
  // until then). What the writes still cost the run's thread counts as writing.
  BackgroundWrites writes;
  for (const std::string& view_name : scenario.images.views) {
    const ViewCamera view = view_camera(view_name, scenario, pictures.bounds);
    const std::vector<std::vector<render::Image>> thumbnails =
        render_method_frames(state, pictures, renderer, view, writes);
    const std::vector<render::Image> reference_thumbnails =
        render_reference_row(state, pictures, renderer, view, writes);
    throw_if_interrupted();
    // A shard lacks the other shards' rows: `merge` writes the sheets.
    if (!state.options.shard)
      write_view_sheets(state, pictures, view_name, thumbnails, reference_thumbnails, writes);
  }
  // Close-ups of the joint and heat maps on the first view, in the sheets' columns, and the
  // 3D viewer's data; a shard stores its rows for `merge` instead.
  if (!scenario.images.views.empty()) {
    const AnimationViewsInput input = views_input(pictures, scenario.images.views.front());
    if (state.options.shard) {
      write_shard_subjects(state, pictures, input);
    } else {
      SheetViewsTimes view_times;
      write_animation_views(input, renderer, state.options.folder, state.viewer_scripts,
                            state.report, writes, view_times);
      state.report.times.render_s += view_times.render_s;
      state.report.times.write_s += view_times.write_s;
    }
  }
  writes.rethrow_first();
  state.report.times.write_s += writes.caller_seconds();
}

}  // namespace ccm::reports::detail
