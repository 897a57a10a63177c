// ReferenceProvider: the three kinds of reference, the disk cache of the elastic one, and
// the rule that a reference which cannot be built leaves its frames empty with a reason.
#include "reference_provider.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <ccm/core/errors.hpp>
#include <ccm/io/mesh_io.hpp>
#include <ccm/validators/arap_reference.hpp>
#include <ccm/validators/elastic_reference.hpp>
#include <chrono>
#include <utility>

namespace ccm::reports::detail {
namespace {

using Clock = std::chrono::steady_clock;

// A frame whose residual is within this factor of the tolerance is kept (with a warning).
constexpr double kStalledFactor = 10.0;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

bool same_pose(const Pose& a, const Pose& b) {
  if (a.local.size() != b.local.size()) return false;
  for (std::size_t i = 0; i < a.local.size(); ++i)
    if (!a.local[i].matrix().isApprox(b.local[i].matrix(), 1e-12)) return false;
  return true;
}

validators::ElasticOptions elastic_options(const Scenario& scenario) {
  validators::ElasticOptions options;
  const ReferenceSettings& ref = scenario.reference;
  options.cell_size = ref.cell_size;
  options.core_radius = ref.core_radius;
  options.core_stop = ref.core_stop;
  options.poisson_ratio = ref.poisson_ratio;
  options.contact_gap = ref.contact_gap;
  options.contact_reach = ref.contact_reach;
  options.contact_stiffness = ref.contact_stiffness;
  options.solve_reach = ref.solve_reach;
  options.max_step_deg = ref.max_step_deg;
  options.max_iterations = static_cast<unsigned>(ref.max_iterations);
  options.tolerance = ref.tolerance;
  return options;
}

}  // namespace

ReferenceProvider::ReferenceProvider(const Scene& scene, const Scenario& scenario,
                                     const validators::ReferenceCache& cache,
                                     ReferenceActivityFunction activity)
    : scene_(scene), scenario_(scenario), cache_(cache), activity_(std::move(activity)) {
  if (scenario.reference.kind != "meshes") return;
  const std::size_t vertices = scene.rig.bind_mesh.vertex_count();
  for (const std::filesystem::path& path : scenario.reference.meshes) {
    Mesh mesh = read_mesh(path);
    if (mesh.vertex_count() != vertices)
      throw InputError(fmt::format(
          "{}: reference mesh has {} vertices, scene '{}' has {} (one vertex per bind vertex, "
          "in the same order)",
          path.string(), mesh.vertex_count(), scene.name, vertices));
    meshes_.push_back(std::move(mesh.positions));
  }
}

ReferenceProvider::~ReferenceProvider() = default;

std::vector<ReferenceFrame> ReferenceProvider::unavailable(std::size_t count,
                                                           const std::string& reason) {
  std::vector<ReferenceFrame> frames(count);
  for (ReferenceFrame& f : frames) f.reason = reason;
  return frames;
}

std::vector<ReferenceFrame> ReferenceProvider::over_budget(std::size_t count,
                                                           const std::string& reason) {
  warnings_.add("reference_budget", reason);
  return unavailable(count, reason);
}

std::vector<ReferenceFrame> ReferenceProvider::frames(const Animation& animation) {
  const std::string& kind = scenario_.reference.kind;
  if (kind == "meshes") {
    if (meshes_.size() != animation.frames.size())
      throw InputError(fmt::format(
          "{}: [reference] meshes lists {} files, scene '{}' animation '{}' has {} frames (one "
          "mesh per frame, in order)",
          scenario_.source, meshes_.size(), scene_.name, animation.name, animation.frames.size()));
    std::vector<ReferenceFrame> frames(meshes_.size());
    for (std::size_t f = 0; f < frames.size(); ++f) frames[f].positions = meshes_[f];
    return frames;
  }
  std::vector<Pose> poses;
  for (const Frame& f : animation.frames) poses.push_back(f.pose);
  const std::string what = fmt::format("{}/{}", scene_.name, animation.name);
  return kind == "surface_arap" ? surface_arap(poses, what) : elastic(poses, what);
}

std::vector<Vec3> ReferenceProvider::shape(const Pose& pose) {
  if (scenario_.reference.kind == "meshes") {
    for (const Animation& animation : scene_.animations)
      for (std::size_t f = 0; f < animation.frames.size() && f < meshes_.size(); ++f)
        if (same_pose(animation.frames[f].pose, pose)) return meshes_[f];
    return {};
  }
  const std::vector<Pose> poses{pose};
  const std::string what = fmt::format("{} sample", scene_.name);
  std::vector<ReferenceFrame> frames =
      scenario_.reference.kind == "surface_arap" ? surface_arap(poses, what) : elastic(poses, what);
  return std::move(frames.front().positions);
}

std::vector<ReferenceFrame> ReferenceProvider::elastic(const std::vector<Pose>& poses,
                                                       const std::string& what) {
  // Started before the solver is built: a build this call pays for is part of its cost.
  ReferenceWatch watch(what, poses.size(), scenario_.reference.budget_s, activity_);
  const validators::ElasticOptions options = elastic_options(scenario_);
  const Rig& rig = scene_.rig;
  const std::size_t vertices = rig.bind_mesh.vertex_count();
  const std::string key = validators::elastic_cache_key(rig, options, poses);
  std::optional<std::vector<validators::ElasticFrame>> solved =
      cache_.load(key, poses.size(), vertices);
  if (solved) {
    ++cost_.cache_hits;
  } else {
    if (cache_.enabled()) ++cost_.cache_misses;
    if (!built_) {
      built_ = true;
      try {
        // The mesher (TetGen, a child process) answers the same watch: a signal or the
        // budget stops it too.
        const Clock::time_point mesh_start = Clock::now();
        elastic_ =
            std::make_unique<validators::ElasticReference>(rig, options, [&watch] { watch(); });
        cost_.mesh_s += seconds_since(mesh_start);
        build_warnings_.merge(elastic_->warnings());
      } catch (const ReferenceBudgetExceeded& exceeded) {
        // Not built within this clip's budget: the next clip may try again.
        built_ = false;
        return over_budget(poses.size(), exceeded.what());
      } catch (const InputError& error) {
        problem_ = fmt::format("no reference: {}", error.what());
        build_warnings_.add("reference_unavailable", problem_);
      }
      warnings_.merge(build_warnings_);
    }
    if (!elastic_) return unavailable(poses.size(), problem_);
    const Clock::time_point solve_start = Clock::now();
    try {
      // One callback for both ways a solve stops: a signal (Interrupted ends the run) and the
      // budget (this clip has no reference; nothing is cached).
      solved = elastic_->solve(poses, [&watch] { watch(); });
    } catch (const ReferenceBudgetExceeded& exceeded) {
      cost_.solve_s += seconds_since(solve_start);
      return over_budget(poses.size(), exceeded.what());
    }
    cost_.solve_s += seconds_since(solve_start);
    if (const std::string problem = cache_.store(key, *solved); !problem.empty())
      warnings_.add("reference_cache_unwritable",
                    fmt::format("reference cache {}: {}", cache_.folder().string(), problem));
  }
  std::vector<ReferenceFrame> frames(poses.size());
  for (std::size_t f = 0; f < poses.size(); ++f) {
    const validators::ElasticFrame& e = (*solved)[f];
    ReferenceFrame& out = frames[f];
    out.iterations = e.iterations;
    out.residual = e.residual;
    out.inverted_tets = static_cast<double>(e.inverted_tets);
    // A frame that stalled just above the tolerance (the contact projection can make the
    // last digits cycle) keeps its shape with a counted warning; one that is clearly not
    // converged has no reference.
    if (!e.converged) {
      const std::string what = fmt::format(
          "the elastic solve did not converge ({} Newton iterations, decrement {:.3g} of mu x "
          "volume against a tolerance of {:.3g})",
          e.iterations, e.residual, options.tolerance);
      if (!(e.residual <= kStalledFactor * options.tolerance)) {
        out.reason = "no reference: " + what;
        warnings_.add("reference_not_converged", out.reason);
        continue;
      }
      warnings_.add("reference_stalled",
                    fmt::format("{} (kept: within {}x)", what, kStalledFactor));
    }
    out.positions = e.positions;
  }
  return frames;
}

std::vector<ReferenceFrame> ReferenceProvider::surface_arap(const std::vector<Pose>& poses,
                                                            const std::string& what) {
  const ReferenceWatch watch(what, poses.size(), scenario_.reference.budget_s, activity_);
  const Rig& rig = scene_.rig;
  if (!built_) {
    built_ = true;
    try {
      const validators::ArapReference probe(rig);  // the rig's problems, once
      build_warnings_.merge(probe.warnings());
    } catch (const InputError& error) {
      problem_ = fmt::format("no reference: {}", error.what());
      build_warnings_.add("reference_unavailable", problem_);
    }
    warnings_.merge(build_warnings_);
  }
  if (!problem_.empty()) return unavailable(poses.size(), problem_);
  const Clock::time_point start = Clock::now();
  std::vector<ReferenceFrame> frames(poses.size());
  // Frames are solved one per task, so the budget is checked between frames (a frame's solve
  // is not interrupted); all of the clip's frames go when it is passed, as for the elastic
  // reference, so that a clip has a reference or none.
  try {
    tbb::parallel_for(std::size_t{0}, poses.size(), [&](std::size_t f) {
      watch.check();
      // A fresh solver per frame: a reused CGAL deformation object carries state from its
      // previous solve (differences of 1e-13 at the 180 degree twist), which would make the
      // shapes depend on how frames were spread over threads.
      try {
        const validators::ArapReference solver(rig);
        validators::ReferenceShape shape = solver.solve(poses[f]);
        frames[f].iterations = shape.iterations;
        frames[f].residual = shape.final_energy_change;
        frames[f].positions = std::move(shape.positions);
      } catch (const InputError& error) {
        frames[f].reason = fmt::format("no reference: {}", error.what());
      }
    });
  } catch (const ReferenceBudgetExceeded& exceeded) {
    cost_.solve_s += seconds_since(start);
    return over_budget(poses.size(), exceeded.what());
  }
  for (const ReferenceFrame& f : frames)
    if (!f.reason.empty()) warnings_.add("reference_unavailable", f.reason);
  cost_.solve_s += seconds_since(start);
  return frames;
}

}  // namespace ccm::reports::detail
