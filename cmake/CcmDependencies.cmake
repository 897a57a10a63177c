# Every third-party library comes from Debian 12 (scripts/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(assimp REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(embree 3.13 REQUIRED)
find_package(OpenImageIO REQUIRED)
# Debian's OpenImageIO 2.4 config lists /usr/include/opencv4 as an include directory, which
# only exists with libopencv-dev (which OpenImageIO's headers never need); CMake refuses a
# missing include path, so drop it rather than install OpenCV.
get_target_property(ccm_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER ccm_oiio_includes EXCLUDE REGEX "opencv")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES "${ccm_oiio_includes}"
  INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "")

find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
