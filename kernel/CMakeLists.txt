# kernel: meshes, skeletons, weights, scenes and deformers. No CGAL, Embree or OpenImageIO
# here (checked by the kernel_has_no_forbidden_includes test).
# Sources are globbed from src/ (new files join by themselves). Assimp is included only by
# the file IO sources, meant to become a private IO library: rig_import*.cpp (the steps in
# rig_import_steps.hpp), rig_export.cpp, isolated_import_probe.cpp, assimp_conversion.hpp.
# Rigging a file's rig for the suite (rig_completion.cpp) is not IO and does not see Assimp.
ccm_folder_library(ccm_kernel)
target_link_libraries(ccm_kernel
  PUBLIC Eigen3::Eigen TBB::tbb
  PUBLIC fmt::fmt
  PRIVATE OpenMeshCore assimp::assimp nlohmann_json::nlohmann_json)
target_compile_definitions(ccm_kernel PUBLIC _USE_MATH_DEFINES)
