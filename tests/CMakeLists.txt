# One GoogleTest executable per library folder; one source file per unit under test.
include(GoogleTest)

function(ccm_test_suite name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    CCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CCM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ccm_target_defaults(${name})
  # Tests never touch the user's cache: the elastic reference's default cache folder is
  # $XDG_CACHE_HOME/ccm-suite/reference, here a folder of the build tree.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900
    ENVIRONMENT "XDG_CACHE_HOME=${PROJECT_BINARY_DIR}/test-cache")
endfunction()

ccm_test_suite(ccm-kernel-tests kernel ccm_kernel)
foreach(area validators renderers reports)
  if(TARGET ccm_${area})
    ccm_test_suite(ccm-${area}-tests ${area} ccm_${area})
  endif()
endforeach()

# test_self_intersection_count.cpp checks PMP's count against a brute force through CGAL's
# exact kernel, so that one test unit includes CGAL (ccm_validators links it privately).
if(TARGET ccm-validators-tests)
  target_link_libraries(ccm-validators-tests PRIVATE CGAL::CGAL)
  # test_spatial_grids.cpp checks the validators' private, CGAL-free grids (face_grid.hpp,
  # overlapping_boxes.hpp) against brute force directly.
  target_include_directories(ccm-validators-tests PRIVATE ${PROJECT_SOURCE_DIR}/validators/src)
endif()

# test_image_io.cpp checks the PNG bytes against OpenImageIO's own conversion (ccm_renderers
# links it privately).
if(TARGET ccm-renderers-tests)
  target_link_libraries(ccm-renderers-tests PRIVATE OpenImageIO::OpenImageIO)
endif()

# The interrupt test signals the real program, not the in-process command line.
if(TARGET ccm-reports-tests)
  target_compile_definitions(ccm-reports-tests PRIVATE CCM_SUITE_BINARY="$<TARGET_FILE:ccm-suite>")
  add_dependencies(ccm-reports-tests ccm-suite)
endif()

# The layering rule of DESIGN.md: kernel/ never includes CGAL, Embree or OpenImageIO.
add_test(NAME kernel_has_no_forbidden_includes
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/kernel
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckKernelIncludes.cmake)

# The kernel's layers include downwards only (kernel/CMakeLists.txt), and the check is shown
# to catch an upward include and a private library on a small tree made to break both rules.
add_test(NAME kernel_layers_include_downwards
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}/kernel
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckKernelLayers.cmake)
add_test(NAME kernel_layers_check_rejects_an_upward_include
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/kernel/data/layer_violation
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckKernelLayers.cmake)
set_tests_properties(kernel_layers_check_rejects_an_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "reads_a_mesh_file.cpp.*may include only deform;core.*uses_assimp.cpp.*private to kernel/io")

# A program that only deforms links ccm_deform (and ccm_core under it), nothing of the file
# formats: this executable is linked with that alone and deforms a small rig.
add_executable(ccm-deform-only-test kernel/deform_only/deform_only_test.cpp)
target_link_libraries(ccm-deform-only-test PRIVATE ccm_deform GTest::gtest_main)
ccm_target_defaults(ccm-deform-only-test)
gtest_discover_tests(ccm-deform-only-test DISCOVERY_TIMEOUT 60)

# A real single-node Slurm cluster runs scripts/slurm/ccm-nightly (docs/slurm.md); exit 77
# (skipped) where Slurm or munge is not installed. Not in the sanitizer build: it tests the
# scheduler scripts, and its ccm-suite runs are covered there by the reports tests.
if(TARGET ccm-suite AND NOT CCM_SANITIZE)
  add_test(NAME slurm_local_cluster
    COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/local_cluster_test.sh $<TARGET_FILE:ccm-suite>)
  set_tests_properties(slurm_local_cluster PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS slurm)
endif()

# The FEniCSx anchor of the elastic reference (issue 26, docs/validators.md): the default
# cylinder's reference at 30 and 60 degrees against an independent P2 solve of the same model,
# shape distance RMS <= 0.03 and max <= 0.10 limb radii. Exit 77 (skipped) only when Debian's
# python3 cannot import dolfinx (scripts/install-deps.sh test installs it). Not in the
# sanitizer build: minutes of Python around one exporter run, whose code the sanitized
# validators' tests already run.
if(TARGET ccm-reference-export AND NOT CCM_SANITIZE)
  add_test(NAME anchor_fenics_cylinder_bend
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/anchor/run_anchor.sh
            $<TARGET_FILE:ccm-reference-export> ${CMAKE_CURRENT_BINARY_DIR}/anchor)
  set_tests_properties(anchor_fenics_cylinder_bend PROPERTIES
    SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS anchor)
endif()

# The sanitizer build checks that its sanitizers catch what they should (tests/sanitizers).
if(CCM_SANITIZE)
  add_subdirectory(sanitizers)
endif()
