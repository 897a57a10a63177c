#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <ccm/core/errors.hpp>
#include <ccm/core/vertex_normals.hpp>
#include <ccm/rigging/auto_ccm_layout.hpp>
#include <ccm/rigging/geodesic_distance.hpp>
#include <map>
#include <optional>

namespace ccm {
namespace {

bool is_cluster(ClusterKind k) {
  return k != ClusterKind::kFree;
}

// The two strongest influences of a vertex (the second has bone -1 when there is none).
std::pair<int, int> two_strongest(std::span<const Influence> influences) {
  int first = -1, second = -1;
  double w1 = -1.0, w2 = -1.0;
  for (const Influence& inf : influences) {
    if (inf.weight > w1) {
      second = first, w2 = w1;
      first = static_cast<int>(inf.bone), w1 = inf.weight;
    } else if (inf.weight > w2) {
      second = static_cast<int>(inf.bone), w2 = inf.weight;
    }
  }
  return {first, second};
}

class ChainBuilder {
 public:
  ChainBuilder(const Mesh& mesh, const SkinWeights& weights, const CcmLayout& layout,
               const AutoLayoutOptions& options)
      : mesh_(mesh), weights_(weights), layout_(layout), options_(options), graph_(mesh) {
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
      if (layout.kind[v] == ClusterKind::kLbs) lbs_by_bone_[weights.dominant(v).bone].push_back(v);
    std::vector<std::uint32_t> all;
    for (std::uint32_t v = 0; v < mesh.vertex_count(); ++v)
      if (is_cluster(layout.kind[v])) all.push_back(v);
    any_cluster_ = geodesic_distance(graph_, all);
  }

  // The knot-to-knot run of vertices through free vertex v: cluster vertex A, the vertices
  // between, cluster vertex B, with one further cluster vertex added outside each end when a
  // walk finds one. Empty when v cannot be bound.
  std::vector<std::uint32_t> chain_through(std::uint32_t v) {
    std::vector<std::uint32_t> core = core_between_bone_regions(v);
    if (core.empty()) core = core_by_walking(v);
    if (core.size() < 3) return {};
    double core_length = 0.0;
    for (std::size_t k = 1; k < core.size(); ++k)
      core_length += (mesh_.positions[core[k]] - mesh_.positions[core[k - 1]]).norm();
    const double reach = options_.outer_knot_reach * core_length;
    std::vector<std::uint32_t> chain;
    if (const auto outer = outer_knot(core[1], core[0], core, reach)) chain.push_back(*outer);
    chain.insert(chain.end(), core.begin(), core.end());
    if (const auto outer = outer_knot(core[core.size() - 2], core.back(), chain, reach))
      chain.push_back(*outer);
    return chain;
  }

 private:
  // The DESIGN.md rule: the nearest LBS cluster vertex of each of v's two strongest bones by
  // geodesic distance, joined through v. Empty when either region is unreachable or the two
  // paths leave v in the same direction (v is not between the regions).
  std::vector<std::uint32_t> core_between_bone_regions(std::uint32_t v) {
    const auto [a, b] = two_strongest(weights_.of(v));
    if (a < 0 || b < 0 || a == b) return {};
    const GeodesicField* fa = field_of(static_cast<std::uint32_t>(a));
    const GeodesicField* fb = field_of(static_cast<std::uint32_t>(b));
    if (!fa || !fb || !fa->reached(v) || !fb->reached(v)) return {};
    std::vector<std::uint32_t> to_a = fa->path_to_source(v), to_b = fb->path_to_source(v);
    std::vector<std::uint32_t> core(to_a.rbegin(), to_a.rend());
    core.insert(core.end(), to_b.begin() + 1, to_b.end());
    if (!simple(core) || !knots_only_at_ends_or_inside(core)) return {};
    return core;
  }

  // For a vertex with one bone (or whose bone regions do not bracket it): the nearest LBS
  // cluster vertex of its dominant bone (else the nearest cluster vertex of any kind), then a
  // straight walk away from it to the next cluster vertex. Preferring the bone's own region
  // keeps the chain running along the limb rather than round it to a nearby sample or bulge
  // cluster.
  std::vector<std::uint32_t> core_by_walking(std::uint32_t v) {
    const GeodesicField* own = field_of(weights_.dominant(v).bone);
    const GeodesicField& field = own && own->reached(v) ? *own : any_cluster_;
    if (!field.reached(v)) return {};
    std::vector<std::uint32_t> to_a = field.path_to_source(v);  // v ... A
    if (to_a.size() < 2) return {};
    const Vec3 away = mesh_.positions[v] - mesh_.positions[to_a[1]];
    std::vector<std::uint32_t> walked = walk(v, away, to_a);  // after v ... B
    if (walked.empty()) return {};
    std::vector<std::uint32_t> core(to_a.rbegin(), to_a.rend());
    core.insert(core.end(), walked.begin(), walked.end());
    if (!simple(core)) return {};
    return core;
  }

  // The next cluster vertex beyond `end`, walking on from `before` -> `end`.
  std::optional<std::uint32_t> outer_knot(std::uint32_t before, std::uint32_t end,
                                          const std::vector<std::uint32_t>& avoid, double reach) {
    const Vec3 direction = mesh_.positions[end] - mesh_.positions[before];
    std::vector<std::uint32_t> walked = walk(end, direction, avoid, reach);
    // Too short a limb for the reach: the next cluster vertex is still better than a phantom.
    if (walked.empty() && reach > 0.0) walked = walk(end, direction, avoid, 0.0);
    if (walked.empty()) return std::nullopt;
    return walked.back();
  }

  // Steps from `start` to the neighbour most aligned with the running direction (within 60
  // degrees) until it reaches a cluster vertex; the vertices stepped on, ending with that
  // cluster vertex. Empty when the walk turns back, dead-ends or runs too long.
  std::vector<std::uint32_t> walk(std::uint32_t start, Vec3 direction,
                                  const std::vector<std::uint32_t>& avoid,
                                  double min_distance = 0.0) const {
    double walked = 0.0;
    std::vector<std::uint32_t> path;
    if (direction.norm() <= 0.0) return path;
    direction.normalize();
    std::uint32_t at = start;
    for (int step = 0; step < options_.max_walk_edges; ++step) {
      double best_cos = 0.5;
      std::optional<std::uint32_t> best;
      for (const EdgeTo& e : graph_.neighbours(at)) {
        if (e.length <= 0.0) continue;
        if (std::find(avoid.begin(), avoid.end(), e.vertex) != avoid.end() ||
            std::find(path.begin(), path.end(), e.vertex) != path.end() || e.vertex == start)
          continue;
        const double c =
            (mesh_.positions[e.vertex] - mesh_.positions[at]).dot(direction) / e.length;
        if (c > best_cos) best_cos = c, best = e.vertex;
      }
      if (!best) return {};
      walked += (mesh_.positions[*best] - mesh_.positions[at]).norm();
      direction = (mesh_.positions[*best] - mesh_.positions[at]).normalized();
      at = *best;
      path.push_back(at);
      if (is_cluster(layout_.kind[at]) && walked >= min_distance) return path;
    }
    return {};
  }

  const GeodesicField* field_of(std::uint32_t bone) {
    const auto sources = lbs_by_bone_.find(bone);
    if (sources == lbs_by_bone_.end()) return nullptr;
    auto it = fields_.find(bone);
    if (it == fields_.end())
      it = fields_.emplace(bone, geodesic_distance(graph_, sources->second)).first;
    return &it->second;
  }

  static bool simple(const std::vector<std::uint32_t>& path) {
    std::vector<std::uint32_t> sorted = path;
    std::sort(sorted.begin(), sorted.end());
    return std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
  }

  // Cluster vertices met on the way (a sample cluster in a blend region) are fine as inner
  // knots; the ends must be cluster vertices.
  bool knots_only_at_ends_or_inside(const std::vector<std::uint32_t>& core) const {
    return is_cluster(layout_.kind[core.front()]) && is_cluster(layout_.kind[core.back()]);
  }

  const Mesh& mesh_;
  const SkinWeights& weights_;
  const CcmLayout& layout_;
  const AutoLayoutOptions& options_;
  MeshEdgeGraph graph_;
  std::map<std::uint32_t, std::vector<std::uint32_t>> lbs_by_bone_;
  std::map<std::uint32_t, GeodesicField> fields_;
  GeodesicField any_cluster_;
};

// Steps from `from` to the unvisited neighbour most aligned with `direction` (within 60
// degrees); nullopt when there is none.
std::optional<std::uint32_t> straight_step(const Mesh& mesh, const MeshEdgeGraph& graph,
                                           std::uint32_t from, const Vec3& direction,
                                           const std::vector<std::uint32_t>& visited) {
  double best_cos = 0.5;
  std::optional<std::uint32_t> best;
  for (const EdgeTo& e : graph.neighbours(from)) {
    if (e.length <= 0.0 || std::find(visited.begin(), visited.end(), e.vertex) != visited.end())
      continue;
    const double c = (mesh.positions[e.vertex] - mesh.positions[from]).dot(direction) / e.length;
    if (c > best_cos) best_cos = c, best = e.vertex;
  }
  return best;
}

// The chains round the limb through the sample clusters (AutoLayoutOptions::ring_chain_reach):
// for each sample vertex not yet on one, a straight walk each way across the chain through
// it (along normal x chain direction), over the sample cluster and then `reach + 1` free
// vertices. Walks that meet another cluster kind, dead-end, or end on a vertex no chain
// places, give no chain.
std::vector<SplineChain> ring_chains_through_samples(const Mesh& mesh, const CcmLayout& layout,
                                                     const std::vector<bool>& covered, int reach) {
  std::vector<SplineChain> out;
  if (reach <= 0) return out;
  const MeshEdgeGraph graph(mesh);
  const std::vector<Vec3> normals = vertex_normals(mesh);
  std::vector<bool> on_ring(mesh.vertex_count(), false);
  for (std::uint32_t s = 0; s < mesh.vertex_count(); ++s) {
    if (layout.kind[s] != ClusterKind::kSample || on_ring[s]) continue;
    // The limb's direction at s: its neighbours on a chain along the limb.
    std::optional<Vec3> along;
    for (const SplineChain& chain : layout.chains) {
      const auto it = std::find(chain.vertices.begin(), chain.vertices.end(), s);
      if (it == chain.vertices.end() || it == chain.vertices.begin() ||
          it + 1 == chain.vertices.end())
        continue;
      along = mesh.positions[*(it + 1)] - mesh.positions[*(it - 1)];
      break;
    }
    if (!along) continue;
    const Vec3 across = normals[s].cross(*along);
    if (!(across.norm() > 0.0)) continue;
    std::vector<std::uint32_t> visited{s};
    std::array<std::vector<std::uint32_t>, 2> sides;
    bool ok = true;
    for (int side = 0; side < 2 && ok; ++side) {
      Vec3 direction = (side == 0 ? -1.0 : 1.0) * across.normalized();
      std::uint32_t at = s;
      int free_steps = 0;
      while (ok && free_steps < reach + 1) {
        const auto next = straight_step(mesh, graph, at, direction, visited);
        if (!next || (layout.kind[*next] != ClusterKind::kFree &&
                      layout.kind[*next] != ClusterKind::kSample)) {
          ok = false;
          break;
        }
        direction = (mesh.positions[*next] - mesh.positions[at]).normalized();
        at = *next;
        visited.push_back(at);
        sides[side].push_back(at);
        if (layout.kind[at] == ClusterKind::kFree) ++free_steps;
      }
      // The two end vertices are derived knots: chains along the limb must place them.
      const auto& walked = sides[side];
      ok = ok && walked.size() >= 2 && covered[walked.back()] && covered[walked[walked.size() - 2]];
    }
    if (!ok) continue;
    SplineChain chain;
    chain.derived_end_knots = 2;
    chain.vertices.assign(sides[0].rbegin(), sides[0].rend());
    chain.vertices.push_back(s);
    chain.vertices.insert(chain.vertices.end(), sides[1].begin(), sides[1].end());
    for (const std::uint32_t v : chain.vertices)
      if (layout.kind[v] == ClusterKind::kSample) on_ring[v] = true;
    out.push_back(std::move(chain));
  }
  return out;
}

}  // namespace

CcmLayout build_auto_ccm_layout(const Mesh& mesh, const SkinWeights& weights,
                                const AutoLayoutOptions& options, const std::string& source,
                                WarningLog* warnings, AutoLayoutSummary* summary) {
  const std::size_t n = mesh.vertex_count();
  // A mesh and weights of different rigs: the caller's mistake, no file makes one.
  if (weights.vertex_count() != n)
    throw LogicError(
        fmt::format("{}: {} weight rows for {} vertices", source, weights.vertex_count(), n));
  CcmLayout layout;
  layout.kind.assign(n, ClusterKind::kFree);
  layout.procedural_weight.assign(n, 0.0);
  if (options.dominance_threshold <= 1.0) {
    // Per bone: the absolute threshold, or the relative one where the bone never reaches it.
    std::vector<double> strongest(weights.bone_count(), 0.0);
    for (std::size_t v = 0; v < n; ++v) {
      const Influence d = weights.dominant(v);
      strongest[d.bone] = std::max(strongest[d.bone], d.weight);
    }
    for (std::size_t v = 0; v < n; ++v) {
      const Influence d = weights.dominant(v);
      const double threshold = strongest[d.bone] >= options.dominance_threshold
                                   ? options.dominance_threshold
                                   : options.relative_dominance * strongest[d.bone];
      if (d.weight >= threshold) layout.kind[v] = ClusterKind::kLbs;
    }
  }

  for (const UserClusterGroup& g : options.groups) {
    if (g.bone >= static_cast<int>(weights.bone_count()))
      throw InputError(fmt::format("{}: cluster group '{}': bone {} of {}", source, g.name, g.bone,
                                   weights.bone_count()));
    if (!g.procedural_weights.empty() && g.procedural_weights.size() != g.vertices.size())
      throw InputError(fmt::format("{}: cluster group '{}': {} procedural weights for {} vertices",
                                   source, g.name, g.procedural_weights.size(), g.vertices.size()));
    std::vector<std::uint32_t> members = g.vertices;
    std::vector<double> profile = g.procedural_weights;
    profile.resize(members.size(), 1.0);
    if (g.bone >= 0)
      for (std::uint32_t v = 0; v < n; ++v)
        for (const Influence& inf : weights.of(v))
          if (static_cast<int>(inf.bone) == g.bone && inf.weight >= g.min_weight) {
            members.push_back(v);
            profile.push_back(1.0);
          }
    for (std::size_t k = 0; k < members.size(); ++k) {
      const std::uint32_t v = members[k];
      if (v >= n)
        throw InputError(
            fmt::format("{}: cluster group '{}' lists vertex {} of {}", source, g.name, v, n));
      layout.kind[v] = g.kind;
      if (g.kind == ClusterKind::kProcedural) layout.procedural_weight[v] = profile[k];
    }
    if (g.kind == ClusterKind::kProcedural && g.procedural_joint >= 0)
      layout.procedural_joint = g.procedural_joint;
  }

  AutoLayoutSummary s;
  std::vector<bool> covered(n, false);
  std::vector<std::uint32_t> fallback;
  {
    ChainBuilder builder(mesh, weights, layout, options);
    for (std::uint32_t v = 0; v < n; ++v) {
      if (layout.kind[v] != ClusterKind::kFree || covered[v]) continue;
      std::vector<std::uint32_t> chain = builder.chain_through(v);
      if (chain.empty()) {
        fallback.push_back(v);
        continue;
      }
      // Free vertices between the first and last knot of the chain are bound on it.
      const auto first_knot = std::find_if(chain.begin(), chain.end(),
                                           [&](auto u) { return is_cluster(layout.kind[u]); });
      const auto last_knot = std::find_if(chain.rbegin(), chain.rend(),
                                          [&](auto u) { return is_cluster(layout.kind[u]); });
      for (auto it = first_knot; it != last_knot.base(); ++it)
        if (layout.kind[*it] == ClusterKind::kFree) covered[*it] = true;
      layout.chains.push_back(SplineChain{std::move(chain)});
    }
  }
  // Round the limb through the sample clusters, before the interior knots so that those (on
  // the chains along the limb) are not taken for ring-chain vertices.
  {
    std::vector<SplineChain> rings =
        ring_chains_through_samples(mesh, layout, covered, options.ring_chain_reach);
    s.ring_chains = rings.size();
    for (SplineChain& chain : rings) layout.chains.push_back(std::move(chain));
  }
  // Interior knots: evenly by arc length along each chain's run from its first to its last
  // knot, on free vertices only, after all chains exist so that every chain sees the same.
  std::vector<std::uint32_t> interior;
  if (options.interior_knots > 0) {
    for (const SplineChain& chain : layout.chains) {
      if (chain.derived_end_knots > 0) continue;  // round the limb, not through a blend run
      const auto& c = chain.vertices;
      std::vector<double> arc(c.size(), 0.0);
      for (std::size_t k = 1; k < c.size(); ++k)
        arc[k] = arc[k - 1] + (mesh.positions[c[k]] - mesh.positions[c[k - 1]]).norm();
      // The run between the first and last knots that are not outer knots: outer knots were
      // appended without the vertices between, so the run is the chain minus its ends when
      // those are separated from their neighbour by cluster kind alone.
      std::size_t first = 0, last = c.size() - 1;
      while (first < last && layout.kind[c[first + 1]] != ClusterKind::kFree) ++first;
      while (last > first && layout.kind[c[last - 1]] != ClusterKind::kFree) --last;
      if (last <= first + 1) continue;
      const double length = arc[last] - arc[first];
      for (int q = 1; q <= options.interior_knots; ++q) {
        const double target = arc[first] + length * q / (options.interior_knots + 1);
        std::size_t best = first + 1;
        for (std::size_t k = first + 1; k < last; ++k)
          if (std::abs(arc[k] - target) < std::abs(arc[best] - target)) best = k;
        if (layout.kind[c[best]] == ClusterKind::kFree) interior.push_back(c[best]);
      }
    }
    std::sort(interior.begin(), interior.end());
    interior.erase(std::unique(interior.begin(), interior.end()), interior.end());
  }
  for (const std::uint32_t v : interior) layout.kind[v] = ClusterKind::kLbs;
  s.interior_knots = interior.size();
  // Outer knots are walked while other vertices are still free; the LBS fallback comes last
  // so that it does not change the chains already built.
  for (const std::uint32_t v : fallback) {
    layout.kind[v] = ClusterKind::kLbs;
    if (warnings)
      warnings->add("ccm_lbs_fallback",
                    fmt::format("{}: vertex {}: no cluster region reachable on both sides; "
                                "deformed by LBS",
                                source, v));
  }
  s.lbs_fallback = fallback.size();
  s.chains = layout.chains.size();
  for (std::size_t v = 0; v < n; ++v) {
    if (is_cluster(layout.kind[v]))
      ++s.cluster_vertices;
    else
      ++s.free_vertices;
  }
  if (summary) *summary = s;
  return layout;
}

}  // namespace ccm
