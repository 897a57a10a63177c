// The commands on one scene, method and frame: `deform` (the mesh), `render` (a PNG) and
// `validate` (the frame's metrics).
#include <fmt/format.h>

#include <ccm/io/mesh_io.hpp>
#include <ccm/renderers/camera.hpp>
#include <ccm/renderers/image_io.hpp>
#include <ccm/renderers/mesh_renderer.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/method_table.hpp>
#include <ccm/reports/metric_table.hpp>
#include <ccm/reports/scene_factory.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <ccm/validators/reference_cache.hpp>
#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "commands.hpp"
#include "reference_provider.hpp"

namespace ccm::reports::detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// `--method reference`: the reference shape instead of a deformer's (deform, render,
// validate), e.g. to look at the elastic reference's elbow.
constexpr const char* kReferenceMethod = "reference";

// One scene, method and frame: the deform / render / validate commands.
struct SingleJob {
  Scenario scenario;
  Scene scene;
  const Animation* animation = nullptr;
  std::size_t frame = 0;
  MethodInstance method;
  std::vector<Vec3> positions;
  validators::ReferenceCache cache{validators::ReferenceCache::default_folder()};
  std::unique_ptr<detail::ReferenceProvider> reference;
};

std::unique_ptr<SingleJob> prepare_single_job(const SingleJobArguments& args) {
  auto job = std::make_unique<SingleJob>();
  job->scenario = scenario_for(args.scenario_file, args.rig_file);
  const SceneSpec* spec = &job->scenario.scenes.front();
  if (!args.scene.empty()) {
    spec = nullptr;
    for (const SceneSpec& s : job->scenario.scenes)
      if (s.name == args.scene) spec = &s;
    if (!spec)
      throw UsageError(
          fmt::format("--scene: no scene named '{}' in {}", args.scene, job->scenario.source));
  }
  job->scene = build_scene(*spec);
  const std::string animation = !args.animation.empty() ? args.animation
                                : spec->kind == SceneKind::kRig || spec->animations.empty()
                                    ? job->scene.animations.front().name
                                    : spec->animations.front();
  job->animation = job->scene.find_animation(animation);
  if (!job->animation)
    throw UsageError(
        fmt::format("--animation: scene '{}' has no animation '{}'", job->scene.name, animation));
  const auto& frames = job->animation->frames;
  if (args.frame) {
    if (*args.frame < 0 || static_cast<std::size_t>(*args.frame) >= frames.size())
      throw UsageError(fmt::format("--frame: {} is outside 0..{} of {}/{}", *args.frame,
                                   frames.size() - 1, job->scene.name, animation));
    job->frame = static_cast<std::size_t>(*args.frame);
  } else if (args.angle) {
    bool found = false;
    for (std::size_t f = 0; f < frames.size() && !found; ++f)
      if (std::abs(frames[f].angle_deg - *args.angle) < 1e-6) {
        job->frame = f;
        found = true;
      }
    if (!found)
      throw UsageError(fmt::format("--angle: {:g} is not a frame of {}/{} ({:g}..{:g})",
                                   *args.angle, job->scene.name, animation,
                                   frames.front().angle_deg, frames.back().angle_deg));
  } else {
    job->frame = frames.size() - 1;
  }
  ReferenceShapeFunction reference;
  job->reference =
      std::make_unique<detail::ReferenceProvider>(job->scene, job->scenario, job->cache);
  if (args.method == kReferenceMethod) {
    // The reference shape itself: the animation up to this frame (the elastic reference
    // warm-starts from the frames before it).
    Animation prefix = *job->animation;
    prefix.frames.resize(job->frame + 1);
    detail::ReferenceFrame frame = std::move(job->reference->frames(prefix).back());
    if (frame.positions.empty())
      throw InputError(fmt::format("--method reference: scene '{}' has no reference: {}",
                                   job->scene.name, frame.reason));
    job->positions = std::move(frame.positions);
    return job;
  }
  reference = [&job](const Pose& pose) { return job->reference->shape(pose); };
  job->method = make_method(args.method, job->scene, job->scenario, reference);
  job->positions.resize(job->scene.rig.bind_mesh.vertex_count());
  job->method.deformer->deform(job->animation->frames[job->frame].pose, job->positions);
  return job;
}

}  // namespace

int command_deform(const SingleJobArguments& args, const GlobalOptions& global, std::ostream& out) {
  const auto job = prepare_single_job(args);
  Mesh mesh = job->scene.rig.bind_mesh;
  mesh.positions = job->positions;
  write_mesh(args.out, mesh, overwrite_if(args.force));
  if (!global.quiet)
    out << fmt::format("ccm-suite deform: {} {} {} frame {} ({:g} deg) written to {}\n",
                       job->scene.name, args.method, job->animation->name, job->frame,
                       job->animation->frames[job->frame].angle_deg, args.out);
  return 0;
}

int command_render(const SingleJobArguments& args, const GlobalOptions& global, std::ostream& out) {
  render::View view{};
  try {
    view = render::parse_view(args.view);  // before the scene is built: a typo costs nothing
  } catch (const InputError& error) {
    throw UsageError(fmt::format("--view: {}", error.what()));
  }
  const auto job = prepare_single_job(args);
  if (!args.force && fs::exists(args.out))
    throw InputError(fmt::format("{}: already exists; pass --force to replace it", args.out));
  render::MeshRenderer renderer(job->scene.rig.bind_mesh, job->scene.name);
  renderer.update(job->positions);
  render::RenderOptions options;
  options.width = options.height = args.size;
  const render::Camera camera =
      render::frame_camera(view, renderer.bounds(), args.size, args.size, true);
  render::Overlay overlay;
  validators::FrameValidator validator(job->scene.rig);
  overlay.highlighted_faces =
      validator.measure(job->animation->frames[job->frame].pose, job->positions)
          .self_intersecting_faces;
  render::write_png(renderer.render(camera, options, overlay), args.out, overwrite_if(args.force));
  if (!global.quiet)
    out << fmt::format("ccm-suite render: {} {} {} frame {} ({} view) written to {}\n",
                       job->scene.name, args.method, job->animation->name, job->frame, args.view,
                       args.out);
  return 0;
}

int command_validate(const SingleJobArguments& args, const GlobalOptions& global,
                     std::ostream& out) {
  const auto job = prepare_single_job(args);
  const Pose& pose = job->animation->frames[job->frame].pose;
  validators::FrameValidator validator(job->scene.rig);
  // The animation up to this frame: the elastic reference warm-starts from the frames before.
  Animation prefix = *job->animation;
  prefix.frames.resize(job->frame + 1);
  const std::vector<Vec3> reference = job->reference->frames(prefix).back().positions;
  const validators::FrameMetrics metrics = validator.measure(pose, job->positions, reference);
  // Keyed by name: printed, like report.json's metrics, in name order.
  json table;
  for (const FrameMetricInfo& info : frame_metric_table()) {
    const validators::Metric& m = metrics.*info.value;
    table[std::string(info.name)] = m.value ? json(*m.value) : json();
  }
  if (global.json_output) {
    out << json{{"scene", job->scene.name},
                {"method", args.method},
                {"animation", job->animation->name},
                {"frame", job->frame},
                {"angle_deg", job->animation->frames[job->frame].angle_deg},
                {"metrics", table}}
               .dump(1)
        << "\n";
  } else {
    out << fmt::format("{} {} {} frame {} ({:g} deg)\n", job->scene.name, args.method,
                       job->animation->name, job->frame,
                       job->animation->frames[job->frame].angle_deg);
    for (auto it = table.begin(); it != table.end(); ++it)
      out << fmt::format(
          "  {:<26} {}\n", it.key(),
          it->is_null() ? std::string("n/a") : fmt::format("{:.6g}", it->get<double>()));
  }
  return 0;
}

void add_single_job_options(CLI::App& command, SingleJobArguments& args, bool needs_out,
                            const std::string& out_help) {
  command.add_option("--scenario", args.scenario_file, "Scenario file (TOML) defining the scenes")
      ->check(CLI::ExistingFile);
  command.add_option("--rig", args.rig_file, "A skinned mesh file (glTF, FBX, Collada, ...)")
      ->check(CLI::ExistingFile);
  command.add_option("--scene", args.scene, "Scene name (default: the scenario's first)");
  std::vector<std::string> methods = method_names();
  methods.push_back(kReferenceMethod);
  command
      .add_option("--method", args.method,
                  "A method of `ccm-suite run`, or \"reference\" for the scenario's "
                  "reference shape")
      ->capture_default_str()
      ->check(CLI::IsMember(methods));
  command.add_option("--animation", args.animation, "Animation (default: the scene's first)");
  auto* frame = command.add_option("--frame", args.frame, "Frame index (default: the last)");
  command.add_option("--angle", args.angle, "Frame by its angle in degrees")->excludes(frame);
  if (needs_out) command.add_option("--out,-o", args.out, out_help)->required();
  command.add_flag("--force", args.force, "Replace an existing output file");
}

}  // namespace ccm::reports::detail
