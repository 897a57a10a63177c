# Preparing a rig for CCM: joints, automatic layouts, geodesic distances, bend sweeps.
ccm_folder_library(ccm_rigging)
target_link_libraries(ccm_rigging PUBLIC ccm_core)
