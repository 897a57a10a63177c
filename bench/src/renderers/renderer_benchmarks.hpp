#pragma once
// Renderer benchmarks on the 10k- and 1M-vertex cylinders (the frame is LBS at 90 degrees):
//   render_bvh_build/vertices:<N>                          MeshRenderer's constructor
//   render_refit/vertices:<N>                              update(): copy positions + refit
//   render_primary_rays/tbb_threads:<T>/vertices:<N>/pixels:<P>   face_ids(): rays only
//   render_frame/tbb_threads:<T>/vertices:<N>/pixels:<P>          render(): shaded picture
//   render_frame_with_refit/tbb_threads:<T>/vertices:<N>/pixels:<P>  update() + render()
// items_per_second is rays (pixels) per second for the ray benchmarks.
namespace ccm::bench {

void register_renderer_benchmarks();

}  // namespace ccm::bench
