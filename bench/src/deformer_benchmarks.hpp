#pragma once
// Per-frame and bind-time benchmarks of every skinning method on the cylinders:
//   <method>/tbb_threads:<T>/vertices:<N>   one deform() of the 90-degree bend
//   <method>_bind/vertices:<N>              the constructor (all bind-pose work)
// Each family fits O(N) (Complexity), reports vertices/s (items_per_second), bytes/s and
// bytes_per_vertex, and checks its output once before it is timed.
namespace ccm::bench {

void register_deformer_benchmarks();

}  // namespace ccm::bench
