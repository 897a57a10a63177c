# The generated limbs: the paper's cylinder and the arm.
ccm_folder_library(ccm_scenes)
target_link_libraries(ccm_scenes PUBLIC ccm_rigging ccm_core)
