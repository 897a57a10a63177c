#pragma once
// Validator benchmarks on the 10k- and 100k-triangle cylinders, bind (0 deg) and bent (LBS at
// 90 deg, which folds the inner elbow) poses:
//   validator_bind/triangles:<T>                      FrameValidator's constructor
//   validate_frame/triangles:<T>/bend_deg:<A>         FrameValidator::measure, every metric
//   validate_frame_no_hausdorff/...                   the same without the Hausdorff distance
//   cgal_volume/..., cgal_self_intersections_sequential/...,
//   cgal_self_intersections_parallel/tbb_threads:2/..., cgal_hausdorff_to_reference/...
// The cgal_* ones call CGAL's Polygon Mesh Processing directly (the suite only exposes all
// metrics at once): they show what each metric costs and what the parallel variant gains.
namespace ccm::bench {

void register_validator_benchmarks();

}  // namespace ccm::bench
