#pragma once
// Private to reports: the reference shapes of one scene, whichever kind the scenario names
// ([reference] kind: elastic, surface_arap, meshes). Never throws for a reference that cannot
// be built: its frames are then empty with the reason, and the run counts a warning. Each
// solve (a clip, or a sample pose) has the scenario's time budget ([reference] budget_s):
// beyond it that solve's frames are empty with a reason beginning "reference_budget", nothing
// of it is cached, and a warning `reference_budget` is counted (reference_watch.hpp).
#include <ccm/core/scene.hpp>
#include <ccm/core/warnings.hpp>
#include <ccm/reports/scenario.hpp>
#include <ccm/validators/reference_cache.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reference_watch.hpp"

namespace ccm::validators {
class ElasticReference;
}

namespace ccm::reports::detail {

struct ReferenceFrame {
  std::vector<Vec3> positions;  // empty: no reference for this frame (see reason)
  std::string reason;
  std::optional<double> iterations, residual, inverted_tets;
};

struct ReferenceCost {
  double mesh_s = 0.0;   // tetrahedralising and factoring (elastic, on a cache miss)
  double solve_s = 0.0;  // solving (every kind)
  std::size_t cache_hits = 0, cache_misses = 0;
};

class ReferenceProvider {
 public:
  // Loads "meshes" at once (a bad or mismatched file throws InputError naming it); the other
  // kinds build their solver on first need.
  // `activity` (may be empty) hears from every running solve a few times a second.
  ReferenceProvider(const Scene& scene, const Scenario& scenario,
                    const validators::ReferenceCache& cache,
                    ReferenceActivityFunction activity = {});
  ~ReferenceProvider();

  // The reference of every frame of an animation (frames in order: elastic warm-starts).
  std::vector<ReferenceFrame> frames(const Animation& animation);
  // The reference of one pose (a sample shape): empty when unavailable.
  std::vector<Vec3> shape(const Pose& pose);

  // Every warning so far; of those, the ones of building the solver (at most once).
  const WarningLog& warnings() const { return warnings_; }
  const WarningLog& build_warnings() const { return build_warnings_; }
  const ReferenceCost& cost() const { return cost_; }

 private:
  // `what` names the solve in its budget reason and progress ("cylinder/bend").
  std::vector<ReferenceFrame> elastic(const std::vector<Pose>& poses, const std::string& what);
  std::vector<ReferenceFrame> surface_arap(const std::vector<Pose>& poses, const std::string& what);
  std::vector<ReferenceFrame> over_budget(std::size_t count, const std::string& reason);
  std::vector<ReferenceFrame> unavailable(std::size_t count, const std::string& reason);

  const Scene& scene_;
  const Scenario& scenario_;
  const validators::ReferenceCache& cache_;
  ReferenceActivityFunction activity_;
  std::vector<std::vector<Vec3>> meshes_;  // kind = "meshes"
  std::unique_ptr<validators::ElasticReference> elastic_;
  std::string problem_;  // non-empty: the reference cannot be built (why)
  bool built_ = false;
  WarningLog warnings_;
  WarningLog build_warnings_;
  ReferenceCost cost_;
};

}  // namespace ccm::reports::detail
