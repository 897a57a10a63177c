#pragma once
// Automatic CCM set-up for a mesh nobody labelled (DESIGN.md section 3, "Chains"): cluster
// vertices are those dominated by one bone plus user groups; spline chains run through the
// blend regions along geodesic paths between cluster regions; free vertices that cannot be
// put on a chain fall back to LBS clusters and are counted.
#include <ccm/core/ccm_layout.hpp>
#include <ccm/core/mesh.hpp>
#include <ccm/core/skin_weights.hpp>
#include <ccm/core/warnings.hpp>
#include <cstdint>
#include <string>
#include <vector>

namespace ccm {

// A user's cluster group: listed vertices, and/or every vertex whose weight for `bone` is at
// least `min_weight` (a weight-paint threshold). User groups override the dominance rule.
struct UserClusterGroup {
  std::string name;
  ClusterKind kind = ClusterKind::kLbs;
  std::vector<std::uint32_t> vertices;
  int bone = -1;            // with min_weight: the weight-paint threshold selection
  double min_weight = 1.1;  // > 1 selects nothing by weight
  // For kProcedural: the bulge profile of each listed vertex (same order; empty means 1) and
  // the index into Rig::joints that drives it.
  std::vector<double> procedural_weights;
  int procedural_joint = -1;
};

struct AutoLayoutOptions {
  // A vertex whose largest weight is at least this is an LBS cluster vertex: LBS only where
  // LBS is right, the joint region free (a knot inside the blend zone collapses exactly like
  // LBS). Above 1 turns the rule off, so that only user groups are clusters.
  double dominance_threshold = 0.99;
  // Soft-weighted rigs (game exports often never give a vertex more than 0.7): a bone that
  // dominates vertices but none up to dominance_threshold takes those within this fraction of
  // its own largest dominant weight instead, so every such bone has a cluster region.
  double relative_dominance = 0.95;
  std::vector<UserClusterGroup> groups;
  // LBS knots added inside each chain's blend run, evenly by arc length (the free vertex
  // nearest each split point). They helped the world-space splines (SplineFrame::kWorld),
  // which otherwise cut the elbow's corner; they collapse like LBS, so with the bone-frame
  // splines (the default) the joint stays free: 0, exactly the user's groups.
  int interior_knots = 0;
  // The outer knot beyond each end of a chain is the first cluster vertex met at least this
  // many times the chain's knot-to-knot length beyond the end (0: the very next cluster
  // vertex, as DESIGN.md words it). Farther outer knots turn the end tangents along the limb.
  double outer_knot_reach = 0.0;
  // A walk for an outer knot or a missing side stops after this many edges.
  int max_walk_edges = 256;
  // Chains round the limb through each sample cluster vertex (as the generated limbs have,
  // docs/ccm.md): a straight surface walk across the chain through it, on each side over the
  // sample cluster and then this many free vertices plus one, whose two end vertices are
  // derived knots. 0: chains along the limb only.
  int ring_chain_reach = 6;
};

struct AutoLayoutSummary {
  std::size_t cluster_vertices = 0;
  std::size_t interior_knots = 0;  // LBS knots placed inside blend runs (part of the clusters)
  std::size_t free_vertices = 0;   // bound on chains
  std::size_t chains = 0;
  std::size_t lbs_fallback = 0;  // free vertices with no reachable cluster region
  std::size_t ring_chains = 0;   // chains round the limb through the sample clusters
};

// Throws InputError naming `source` when a user group lists a vertex or bone that does not
// exist, LogicError when `weights` has not one row per vertex of `bind_mesh`. Counts
// "ccm_lbs_fallback" warnings for vertices that had to fall back to LBS.
CcmLayout build_auto_ccm_layout(const Mesh& bind_mesh, const SkinWeights& weights,
                                const AutoLayoutOptions& options, const std::string& source,
                                WarningLog* warnings = nullptr,
                                AutoLayoutSummary* summary = nullptr);

}  // namespace ccm
