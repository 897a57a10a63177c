# The data every layer shares: meshes, skeletons and poses, weights, rigs, animations,
# warnings and the error types.
ccm_folder_library(ccm_core)
target_link_libraries(ccm_core PUBLIC Eigen3::Eigen fmt::fmt)
target_compile_definitions(ccm_core PUBLIC _USE_MATH_DEFINES)
