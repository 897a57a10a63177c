#pragma once
// How the Control Cluster Method sees a mesh: each vertex's cluster group, and the spline
// chains (ordered runs of vertices along the limb) on which the free vertices lie.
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
  std::vector<std::uint32_t> vertices;  // ordered along the limb; cluster vertices are knots
};

struct CcmLayout {
  std::vector<ClusterKind> kind;          // one per vertex
  std::vector<SplineChain> chains;        // every free vertex lies on at least one chain
  std::vector<double> procedural_weight;  // per vertex, in [0, 1]: the bulge profile
  int procedural_joint = -1;              // index into Rig::joints driving the bulge

  std::size_t count(ClusterKind k) const;
};

}  // namespace ccm
