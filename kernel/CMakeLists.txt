# kernel: the suite's own geometry, in layers. Each layer links and includes only the layers
# below it (the kernel_layers_include_downwards test checks the includes):
#   core     meshes, skeletons, weights, rigs, poses, animations, warnings, errors
#   util     atomic file output: renderers and reports use it without the deformers
#   deform   LBS, DQS, PSD, CCM and what they are built from (splines, RBF, bulge)
#   rigging  joint estimation, automatic CCM layouts, geodesics, bend sweeps
#   scenes   the generated cylinder and arm
#   io       mesh and rig files; OpenMesh, Assimp and nlohmann/json are private to it
# No CGAL, Embree or OpenImageIO anywhere here (kernel_has_no_forbidden_includes).
add_subdirectory(core)
add_subdirectory(util)
add_subdirectory(deform)
add_subdirectory(rigging)
add_subdirectory(scenes)
add_subdirectory(io)

# All of the kernel, for the folders downstream (validators, renderers, reports, tests).
add_library(ccm_kernel INTERFACE)
target_link_libraries(ccm_kernel
  INTERFACE ccm_core ccm_util ccm_deform ccm_rigging ccm_scenes ccm_io)
