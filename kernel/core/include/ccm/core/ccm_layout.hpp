#pragma once
// How the Control Cluster Method sees a mesh: each vertex's cluster group, and the spline
// chains (ordered runs of vertices across the surface, along the limb or round it) on which
// the free vertices lie.
#include <cstdint>
#include <vector>

namespace ccm {

enum class ClusterKind : std::uint8_t {
  kFree = 0,        // placed on spline chains through the cluster vertices
  kLbs = 1,         // cluster vertex deformed by LBS (paper eq. 2)
  kSample = 2,      // cluster vertex deformed by its own PSD-style sample (paper eq. 3-4)
  kProcedural = 3,  // cluster vertex deformed procedurally (the biceps bulge)
};

const char* to_string(ClusterKind kind);

struct SplineChain {
  std::vector<std::uint32_t> vertices;  // ordered along the surface; cluster vertices are knots
  // The first and the last this many vertices are knots even when they are free: they take
  // the positions the chains without such ends give them, first. This is how a chain round
  // a ring reaches from a sample cluster to free vertices on either side of it (the joint
  // ring has no other cluster vertex to end on). Such chains must not end on a vertex that
  // is itself bound on one of them.
  std::uint32_t derived_end_knots = 0;
};

struct CcmLayout {
  std::vector<ClusterKind> kind;          // one per vertex
  std::vector<SplineChain> chains;        // every free vertex lies on at least one chain
  std::vector<double> procedural_weight;  // per vertex, in [0, 1]: the bulge profile
  int procedural_joint = -1;              // index into Rig::joints driving the bulge

  std::size_t count(ClusterKind k) const;
};

}  // namespace ccm
