# Writing files atomically (a temporary beside the target, then a rename).
ccm_folder_library(ccm_util)
target_link_libraries(ccm_util PUBLIC ccm_core)
