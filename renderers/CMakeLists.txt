# renderers: Embree ray caster, shading, colour maps, image writing and comparison, contact
# sheets. Embree and OpenImageIO stay PRIVATE: the public headers hide them (pimpl), so the
# reports library compiles without their headers.

ccm_folder_library(ccm_renderers)
target_link_libraries(ccm_renderers
  PUBLIC ccm_kernel
  PRIVATE embree OpenImageIO::OpenImageIO TBB::tbb fmt::fmt)

# A quick throughput check (not part of the default build):
#   cmake --build <dir> --target ccm-render-throughput && <dir>/bin/ccm-render-throughput 5
add_executable(ccm-render-throughput EXCLUDE_FROM_ALL tools/render_throughput.cpp)
target_link_libraries(ccm-render-throughput PRIVATE ccm_renderers fmt::fmt)
ccm_target_defaults(ccm-render-throughput)
