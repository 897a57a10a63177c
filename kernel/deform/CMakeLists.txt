# The deformers (LBS, DQS, PSD, CCM) and their parts. A program that only deforms links this
# and ccm_core: no file formats, no Assimp, OpenMesh or JSON.
ccm_folder_library(ccm_deform)
target_link_libraries(ccm_deform PUBLIC ccm_core TBB::tbb)
