# Mesh and rig files. The format libraries are private: only this target compiles them.
ccm_folder_library(ccm_io)
target_link_libraries(ccm_io
  PUBLIC ccm_core ccm_util ccm_rigging
  PRIVATE OpenMeshCore assimp::assimp nlohmann_json::nlohmann_json)
