// The run of one scenario, step by step. Plan the matrix (build the scenes, list the units, a
// shard's part of them and the progress total), then per scene: bind it (its validator, its
// reference, every method it runs), and per animation: solve the reference shapes (every
// method's distances and the PSD/CCM samples use them), deform and measure every frame of every
// method (measuring in parallel across frames: each frame writes only its own slot, so results
// do not depend on the thread count), render (animation_render.cpp), append the runs to the
// report. A frame whose stage throws is recorded as failed and skipped by its later stages; the
// matrix goes on.
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <ccm/reports/interrupt.hpp>
#include <ccm/reports/matrix_run.hpp>
#include <ccm/reports/method_factory.hpp>
#include <ccm/reports/metric_table.hpp>
#include <ccm/validators/frame_validator.hpp>
#include <ccm/validators/reference_cache.hpp>
#include <cstring>
#include <map>
#include <memory>
#include <span>
#include <utility>

#include "frame_record_from_metrics.hpp"
#include "frame_stages.hpp"
#include "matrix_plan.hpp"
#include "matrix_steps.hpp"
#include "reference_provider.hpp"

namespace ccm::reports {
namespace {

using detail::AnimationReferences;
using detail::Clock;
using detail::MethodFrames;
using detail::StageTimer;

// A scene bound for the run: its reference (whose solver is set up on the first cache miss),
// its validator, and each method the run computes on it, bound once.
struct BoundScene {
  BoundScene(const Scene& scene, const Scenario& scenario, const validators::ReferenceCache& cache,
             detail::ReferenceActivityFunction activity)
      : scene(scene), provider(scene, scenario, cache, std::move(activity)) {}

  const Scene& scene;
  detail::ReferenceProvider provider;
  std::unique_ptr<validators::FrameValidator> validator;
  std::map<std::string, MethodInstance> instances;
};

// The reference's warnings before a call, so that the call's own can be told apart.
struct ReferenceWarningMark {
  std::map<std::string, std::size_t> all;
  std::map<std::string, std::size_t> build;
};

class MatrixRun {
 public:
  MatrixRun(const Scenario& scenario, const RunOptions& options, Progress& progress)
      : state_{scenario, options, progress, report_, {}},
        cache_(scenario.reference.kind == "elastic" ? options.reference_cache
                                                    : std::filesystem::path()) {}

  Report run();

 private:
  void run_scene(const detail::PlannedScene& planned);
  void bind_scene(BoundScene& bound, const std::vector<std::string>& methods);
  void run_animation(BoundScene& bound, const std::string& animation_name);
  AnimationReferences solve_references(BoundScene& bound, const Animation& animation);
  MethodFrames deform(BoundScene& bound, const Animation& animation,
                      const AnimationReferences& references, const std::string& method);
  void measure(BoundScene& bound, const Animation& animation, const AnimationReferences& references,
               std::span<const MethodFrames> earlier, MethodFrames& run);
  void append(std::vector<MethodFrames>& runs);

  void add_warning(const std::string& scene, const std::string& source, const std::string& key,
                   std::size_t count);
  static ReferenceWarningMark mark(const BoundScene& bound);
  void add_reference_warnings(const BoundScene& bound, const std::string& source,
                              const ReferenceWarningMark& before);

  Report report_;
  detail::RunState state_;
  StageTimes& times_ = report_.times;
  const validators::ReferenceCache cache_;
  detail::MatrixPlan plan_;
};

// Every run-wide warning goes through here, with where it came from: a shard's manifest
// keeps the source, so that `merge` counts what two shards both did (build a scene) once.
void MatrixRun::add_warning(const std::string& scene, const std::string& source,
                            const std::string& key, std::size_t count) {
  report_.warnings[key] += count;
  if (state_.options.shard_manifest)
    state_.options.shard_manifest->warning_sources[scene][source][key] += count;
}

ReferenceWarningMark MatrixRun::mark(const BoundScene& bound) {
  return {bound.provider.warnings().counts(), bound.provider.build_warnings().counts()};
}

// The reference's warnings since `before`, without those of building its solver (which
// happens once, in whichever call needs it first).
void MatrixRun::add_reference_warnings(const BoundScene& bound, const std::string& source,
                                       const ReferenceWarningMark& before) {
  const detail::ReferenceProvider& provider = bound.provider;
  for (const auto& [kind, count] : provider.warnings().counts()) {
    const std::size_t build = provider.build_warnings().count(kind) -
                              (before.build.count(kind) ? before.build.at(kind) : 0);
    const std::size_t earlier = before.all.count(kind) ? before.all.at(kind) : 0;
    if (count > earlier + build)
      add_warning(bound.scene.name, source, fmt::format("{}/{}", bound.scene.name, kind),
                  count - earlier - build);
  }
}

Report MatrixRun::run() {
  const Clock::time_point run_start = Clock::now();
  const Scenario& scenario = state_.scenario;
  report_.scenario_name = scenario.name;
  report_.scenario_source = scenario.source;
  report_.scenario_text = scenario.text;
  report_.reference_cache.folder = cache_.folder().string();
  // Every scene is built first: bad input fails before any long computation, and the units
  // of the matrix (and a shard's part of them) and the progress total are known.
  plan_ = detail::plan_matrix(scenario, state_.options);
  report_.failed_scenes = plan_.failed;
  detail::select_units(plan_, scenario, state_.options, report_);
  state_.progress.begin(plan_.total_steps);
  for (const detail::PlannedScene& planned : plan_.scenes) run_scene(planned);
  state_.progress.finish();
  times_.total_s = detail::seconds_since(run_start);
  return std::move(report_);
}

void MatrixRun::run_scene(const detail::PlannedScene& planned) {
  const Scene& scene = planned.scene;
  const std::vector<std::string> methods = plan_.methods_of(scene.name);
  if (methods.empty()) return;  // another shard's scene
  for (const auto& [kind, count] : planned.import_warnings.counts())
    add_warning(scene.name, "import", kind, count);
  throw_if_interrupted();
  // Builds nothing yet; "meshes" are read here, so a bad file fails before any long
  // computation.
  // A running reference solve redraws the terminal's bar: it can take minutes between steps.
  Progress& progress = state_.progress;
  BoundScene bound(scene, state_.scenario, cache_, [&progress](const detail::ReferenceActivity& a) {
    progress.activity(fmt::format("{} reference: solving {} frame{}, {:.0f} s (budget {:g} s)",
                                  a.what, a.frames, a.frames == 1 ? "" : "s", a.elapsed_s,
                                  a.budget_s));
  });
  bind_scene(bound, methods);
  for (const std::string& animation_name : planned.animations) run_animation(bound, animation_name);
  const detail::ReferenceProvider& provider = bound.provider;
  for (const auto& [kind, count] : provider.build_warnings().counts())
    add_warning(scene.name, "reference_build", fmt::format("{}/{}", scene.name, kind), count);
  times_.reference_mesh_s += provider.cost().mesh_s;
  times_.reference_solve_s += provider.cost().solve_s;
  report_.reference_cache.hits += provider.cost().cache_hits;
  report_.reference_cache.misses += provider.cost().cache_misses;
}

// The validator, then the methods: each binds once per scene (binding is part of the deform
// stage; the sample shapes it solves belong to the reference stage).
void MatrixRun::bind_scene(BoundScene& bound, const std::vector<std::string>& methods) {
  const Scene& scene = bound.scene;
  {
    StageTimer timer(times_.validate_s);
    bound.validator = std::make_unique<validators::FrameValidator>(scene.rig);
    for (const auto& [kind, count] : bound.validator->bind_warnings().counts())
      add_warning(scene.name, "bind", fmt::format("{}/{}", scene.name, kind), count);
  }
  const ReferenceShapeFunction reference = [&](const Pose& pose) {
    StageTimer timer(times_.reference_s);
    return bound.provider.shape(pose);
  };
  for (const std::string& method : methods) {
    throw_if_interrupted();
    const double reference_before = times_.reference_s;
    const ReferenceWarningMark before = mark(bound);
    const Clock::time_point start = Clock::now();
    bound.instances.emplace(method, make_method(method, scene, state_.scenario, reference));
    times_.deform_s += detail::seconds_since(start) - (times_.reference_s - reference_before);
    add_reference_warnings(bound, "sample:" + method, before);
  }
}

void MatrixRun::run_animation(BoundScene& bound, const std::string& animation_name) {
  const Scene& scene = bound.scene;
  const Animation& animation = *scene.find_animation(animation_name);
  const std::vector<std::string> methods = plan_.methods_of(scene.name, animation_name);
  if (methods.empty()) return;  // another shard's animation
  const AnimationReferences references = solve_references(bound, animation);
  std::vector<MethodFrames> runs;
  for (const std::string& method : methods) {
    MethodFrames& run = runs.emplace_back(deform(bound, animation, references, method));
    measure(bound, animation, references, std::span(runs).first(runs.size() - 1), run);
  }
  if (state_.options.render)
    detail::render_animation(state_, scene, animation, references, runs, plan_.methods);
  append(runs);
}

// Reference shapes of every frame, in order (the elastic solve warm-starts each frame from
// the previous one; the disk cache keys on the whole sequence), then the reference's own
// figures, reported beside the methods'.
AnimationReferences MatrixRun::solve_references(BoundScene& bound, const Animation& animation) {
  const RunOptions& options = state_.options;
  const std::string& scene = bound.scene.name;
  const std::size_t frame_count = animation.frames.size();
  AnimationReferences references;
  references.positions.resize(frame_count);
  references.records.resize(frame_count);
  {
    StageTimer timer(times_.reference_s);
    // Solved as one sequence (not frame by frame): a fault a test injects into a frame's
    // reference stage fails that frame only, after the sequence is solved.
    const ReferenceWarningMark before = mark(bound);
    references.solved = bound.provider.frames(animation);
    add_reference_warnings(bound, "animation:" + animation.name, before);
    for (std::size_t f = 0; f < frame_count; ++f)
      detail::guard_stage(references.records[f], FrameStage::kReference, [&] {
        detail::enter_stage(options, {scene, animation.name, "", f, FrameStage::kReference});
      });
    for (std::size_t f = 0; f < frame_count; ++f) {
      references.positions[f] = references.solved[f].positions;
      state_.progress.step(
          fmt::format("{}/{} frame {}/{} reference", scene, animation.name, f + 1, frame_count));
    }
  }
  StageTimer timer(times_.validate_s);
  // Measuring the reference belongs to its stage: a frame whose reference cannot be measured
  // fails for every method.
  tbb::parallel_for(std::size_t{0}, frame_count, [&](std::size_t f) {
    FrameRecord& record = references.records[f];
    const detail::ReferenceFrame& solved = references.solved[f];
    detail::guard_stage(record, FrameStage::kReference, [&] {
      if (references.positions[f].empty())
        return detail::add_reference_metrics(solved, nullptr, record);
      const validators::FrameMetrics own =
          bound.validator->measure(animation.frames[f].pose, references.positions[f]);
      detail::add_reference_metrics(solved, &own, record);
    });
  });
  return references;
}

// Every frame of one method, in order (a deformer may keep state from frame to frame), each
// starting from the reference's record of the frame.
MethodFrames MatrixRun::deform(BoundScene& bound, const Animation& animation,
                               const AnimationReferences& references, const std::string& method) {
  const Rig& rig = bound.scene.rig;
  const std::string& scene = bound.scene.name;
  const std::size_t frame_count = animation.frames.size();
  const MethodInstance& instance = bound.instances.at(method);
  MethodFrames run;
  run.method = method;
  RunRecord& record = run.record;
  record.scene = scene;
  record.method = method;
  record.animation = animation.name;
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
    frame = references.records[f];
    frame.index = static_cast<int>(f);
    frame.angle_deg = animation.frames[f].angle_deg;
    frame.time_s = animation.frames[f].time_s;
    detail::guard_stage(frame, FrameStage::kDeform, [&] {
      detail::enter_stage(state_.options, {scene, animation.name, method, f, FrameStage::kDeform});
      const Clock::time_point start = Clock::now();
      instance.deformer->deform(animation.frames[f].pose, run.positions[f]);
      const double elapsed = detail::seconds_since(start);
      frame.frame_ms = 1000.0 * elapsed;
      times_.deform_s += elapsed;
      bool finite = true;
      for (const Vec3& p : run.positions[f]) finite = finite && p.allFinite();
      frame.metrics["non_finite_vertices"] = finite ? 0.0 : 1.0;
      if (!finite) ++non_finite_frames;
    });
    state_.progress.step(fmt::format("{}/{}/{} frame {}/{} deform", scene, animation.name, method,
                                     f + 1, frame_count));
  }
  if (non_finite_frames) record.warnings["non_finite_frames"] += non_finite_frames;
  return run;
}

// The metrics of an earlier method's frame `f` whose deformed positions are bit for bit
// `positions` (the rest pose, variants that coincide on a twist): measure() is deterministic
// and the pose and reference of a frame are every method's, so they are what measuring would
// give. Null when no earlier method measured that shape.
const validators::FrameMetrics* same_shape_measured(std::span<const MethodFrames> earlier,
                                                    std::size_t f,
                                                    const std::vector<Vec3>& positions) {
  for (const MethodFrames& other : earlier) {
    if (other.record.frames[f].failed()) continue;
    const std::vector<Vec3>& theirs = other.positions[f];
    if (theirs.size() == positions.size() &&
        std::memcmp(theirs.data(), positions.data(), positions.size() * sizeof(Vec3)) == 0)
      return &other.metrics[f];
  }
  return nullptr;
}

// Every frame of one method against its reference shape, in parallel across frames; a frame
// whose shape an earlier method of the animation already had takes that frame's metrics.
void MatrixRun::measure(BoundScene& bound, const Animation& animation,
                        const AnimationReferences& references,
                        std::span<const MethodFrames> earlier, MethodFrames& run) {
  const std::string& scene = bound.scene.name;
  const std::size_t frame_count = animation.frames.size();
  RunRecord& record = run.record;
  {
    StageTimer timer(times_.validate_s);
    run.metrics.resize(frame_count);
    tbb::parallel_for(std::size_t{0}, frame_count, [&](std::size_t f) {
      detail::guard_stage(record.frames[f], FrameStage::kValidate, [&] {
        detail::enter_stage(state_.options,
                            {scene, animation.name, run.method, f, FrameStage::kValidate});
        if (const validators::FrameMetrics* same =
                same_shape_measured(earlier, f, run.positions[f]))
          run.metrics[f] = *same;
        else
          run.metrics[f] = bound.validator->measure(animation.frames[f].pose, run.positions[f],
                                                    references.positions[f]);
      });
    });
    for (std::size_t f = 0; f < frame_count; ++f) {
      if (record.frames[f].failed()) continue;
      detail::add_frame_metrics(run.metrics[f], record.frames[f]);
      const detail::ReferenceFrame& solved = references.solved[f];
      if (references.positions[f].empty() && !solved.reason.empty())
        for (const FrameMetricInfo& info : frame_metric_table())
          if (info.distance_to_reference)
            record.frames[f].null_reasons[std::string(info.name)] = solved.reason;
      for (const auto& [kind, count] : run.metrics[f].warnings.counts())
        record.warnings[kind] += count;
    }
  }
  for (std::size_t f = 0; f < frame_count; ++f)
    state_.progress.step(fmt::format("{}/{}/{} frame {}/{} validate", scene, animation.name,
                                     run.method, f + 1, frame_count));
}

void MatrixRun::append(std::vector<MethodFrames>& runs) {
  for (MethodFrames& run : runs) {
    detail::null_failed_frames(run.record);
    report_.runs.push_back(std::move(run.record));
  }
}

}  // namespace

std::vector<WorkUnit> matrix_units(const Scenario& scenario, const RunOptions& options) {
  return detail::plan_matrix(scenario, options).units;
}

Report run_matrix(const Scenario& scenario, const RunOptions& options, Progress& progress) {
  return MatrixRun(scenario, options, progress).run();
}

}  // namespace ccm::reports
