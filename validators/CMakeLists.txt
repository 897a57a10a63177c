# validators: CGAL measures of every deformed frame, and the ARAP reference shapes.
# CGAL stays inside validators/src (three translation units: surface_geometry.cpp,
# arap_reference.cpp, tetrahedralise.cpp; add no other); the public headers use plain
# ccm types only, so nothing that includes them pays CGAL's compile time.
include(CGAL_TBB_support)  # defines CGAL::TBB_support (CGAL_LINKED_WITH_TBB) from TBB_FOUND
if(NOT TARGET CGAL::TBB_support)
  message(FATAL_ERROR "validators: CGAL::TBB_support unavailable (oneTBB not found?)")
endif()

# The elastic reference's Newton systems: CHOLMOD (SuiteSparse) through Eigen.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)

ccm_folder_library(ccm_validators)
target_link_libraries(ccm_validators
  PUBLIC ccm_kernel
  PRIVATE CGAL::CGAL CGAL::TBB_support TBB::tbb ${CHOLMOD_LIBRARY})
target_include_directories(ccm_validators SYSTEM PRIVATE ${CHOLMOD_INCLUDE_DIR})
# Surface_mesh_deformation's default sparse solver and closest-rotation traits are Eigen's.
target_compile_definitions(ccm_validators PRIVATE CGAL_EIGEN3_ENABLED)

# The timing tool behind the figures in docs/validators.md (not a test: nothing is asserted).
add_executable(ccm-validation-timing tools/validation_timing.cpp)
target_link_libraries(ccm-validation-timing PRIVATE ccm_validators TBB::tbb fmt::fmt)
ccm_target_defaults(ccm-validation-timing)

# The suite's side of the FEniCSx anchor (tests/anchor, the ctest labelled anchor): the
# default cylinder's elastic reference at chosen bend angles, written as JSON.
add_executable(ccm-reference-export tools/reference_export.cpp)
target_link_libraries(ccm-reference-export PRIVATE ccm_validators fmt::fmt)
ccm_target_defaults(ccm-reference-export)
