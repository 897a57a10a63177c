#pragma once
// The hand-written baseline every deformer is also compared with: the plain single-threaded
// LBS loop of plain_skinning.hpp (no TBB, no shortcuts), timed on the same cylinders and pose
// as the deformers:
//   baseline_lbs/vertices:<N>
// The summary divides each deformer's frame time by it (ccm_summary "time_vs_baseline_lbs"),
// a yardstick that does not move when the kernel's own LBS gets faster. Its output is checked
// once against the kernel's LBS before it is timed.
namespace ccm::bench {

void register_baseline_benchmarks();

}  // namespace ccm::bench
