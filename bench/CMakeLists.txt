# bench: ccm-bench, one Google Benchmark executable for the whole suite (deformers, memory
# bandwidth, validators, renderers). Run everything with `make bench` (scripts/run-bench.sh);
# only the tiny smoke run below is part of `make test`.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(ccm-bench ${bench_sources})
target_include_directories(ccm-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ccm-bench PRIVATE ccm_kernel benchmark::benchmark TBB::tbb fmt::fmt)
ccm_target_defaults(ccm-bench)

# Validator and renderer benchmarks join the executable when their libraries are built.
foreach(area validators renderers)
  string(TOUPPER ${area} area_upper)
  file(GLOB area_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/*.cpp)
  list(FILTER area_sources EXCLUDE REGEX "/cgal_[^/]*\\.cpp$")
  if(TARGET ccm_${area} AND area_sources)
    target_sources(ccm-bench PRIVATE ${area_sources})
    target_include_directories(ccm-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/${area})
    target_link_libraries(ccm-bench PRIVATE ccm_${area})
    target_compile_definitions(ccm-bench PRIVATE CCM_BENCH_HAVE_${area_upper})
  endif()
endforeach()
# The single-metric validator benchmarks call CGAL directly: one translation unit in its own
# object library, so CGAL's flags (-frounding-math) stay off the deformer benchmarks.
if(TARGET ccm_validators)
  include(CGAL_TBB_support)
  add_library(ccm_bench_cgal OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/src/validators/cgal_metric_benchmarks.cpp)
  target_link_libraries(ccm_bench_cgal PRIVATE ccm_kernel benchmark::benchmark fmt::fmt
                                               CGAL::CGAL CGAL::TBB_support)
  ccm_target_defaults(ccm_bench_cgal)
  target_link_libraries(ccm-bench PRIVATE ccm_bench_cgal)
endif()

# Smoke test: the smallest size of every deformer benchmark, one copy over small arrays and
# one small case of each validator and renderer kind run a few iterations and check their own
# output once (a failed check is reported by Google Benchmark as "ERROR OCCURRED" while the
# exit status stays 0, hence the regular expressions). No figure is asserted.
set(bench_smoke_filter
  "vertices:1000/|stream_copy/tbb_threads:1/|triangles:10000/bend_deg:90/|render_[a-z_]*/(tbb_threads:2/)?vertices:10000/(pixels:512/)?(process_time/)?real")
add_test(NAME bench_smoke
  COMMAND ccm-bench "--benchmark_filter=${bench_smoke_filter}" --benchmark_min_time=0.001)
set_tests_properties(bench_smoke PROPERTIES
  ENVIRONMENT CCM_BENCH_STREAM_MIB=8
  PASS_REGULAR_EXPRESSION "lbs/tbb_threads:1/vertices:1000/"
  FAIL_REGULAR_EXPRESSION "ERROR OCCURRED|Failed to match|terminate called|ccm-bench: "
  TIMEOUT 300)
