#include <assimp/version.h>
#include <fmt/format.h>
#include <sys/utsname.h>
#include <tbb/version.h>
#include <toml++/toml.h>

#include <Eigen/Core>
#include <ccm/reports/machine_info.hpp>
#include <ccm_reports_embedded_texts.hpp>
#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>
#include <thread>

// The headers below belong to libraries linked through validators/ and renderers/; they are
// version headers only (no templates), so including them here costs nothing.
#if __has_include(<CGAL/version.h>)
#include <CGAL/version.h>
#endif
#if __has_include(<embree3/rtcore_config.h>)
#include <embree3/rtcore_config.h>
#endif
#if __has_include(<OpenImageIO/oiioversion.h>)
#include <OpenImageIO/oiioversion.h>
#endif
#if __has_include(<OpenMesh/Core/System/config.h>)
#include <OpenMesh/Core/System/config.h>
#endif

namespace ccm::reports {

std::string suite_version() {
  return CCM_SUITE_VERSION;
}
std::string git_revision() {
  return std::string(embedded::kGitRevision);
}

std::string utc_timestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

MachineInfo describe_machine(int threads) {
  MachineInfo info;
  info.cores = std::thread::hardware_concurrency();
  info.threads = threads;
  info.compiler = CCM_COMPILER_DESCRIPTION;
  utsname name{};
  if (uname(&name) == 0)
    info.os = fmt::format("{} {} {}", name.sysname, name.release, name.machine);
  auto& libs = info.libraries;
  libs["eigen"] =
      fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
  libs["onetbb"] = fmt::format("{}.{}", TBB_VERSION_MAJOR, TBB_VERSION_MINOR);
  libs["assimp"] =
      fmt::format("{}.{}.{}", aiGetVersionMajor(), aiGetVersionMinor(), aiGetVersionPatch());
  libs["fmt"] =
      fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100);
  libs["nlohmann_json"] = fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR,
                                      NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH);
  libs["tomlplusplus"] = fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH);
#ifdef CGAL_VERSION_STR
  libs["cgal"] = CGAL_VERSION_STR;
#endif
#ifdef RTC_VERSION_STRING
  libs["embree"] = RTC_VERSION_STRING;
#endif
#ifdef OIIO_VERSION_STRING
  libs["openimageio"] = OIIO_VERSION_STRING;
#endif
#ifdef OM_VERSION
  libs["openmesh"] = fmt::format("{}.{}.{}", OM_GET_VER, OM_GET_MAJ, OM_GET_MIN);
#endif
  return info;
}

}  // namespace ccm::reports
