# kernel: meshes, skeletons, weights, scenes and deformers. No CGAL, Embree or OpenImageIO
# here (checked by the kernel_has_no_forbidden_includes test).
ccm_folder_library(ccm_kernel)
target_link_libraries(ccm_kernel
  PUBLIC Eigen3::Eigen TBB::tbb
  PUBLIC fmt::fmt
  PRIVATE OpenMeshCore assimp::assimp nlohmann_json::nlohmann_json)
target_compile_definitions(ccm_kernel PUBLIC _USE_MATH_DEFINES)
