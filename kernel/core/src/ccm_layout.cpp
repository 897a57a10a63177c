#include <algorithm>
#include <ccm/core/ccm_layout.hpp>

namespace ccm {

const char* to_string(ClusterKind kind) {
  switch (kind) {
    case ClusterKind::kFree:
      return "free";
    case ClusterKind::kLbs:
      return "lbs";
    case ClusterKind::kSample:
      return "sample";
    case ClusterKind::kProcedural:
      return "procedural";
  }
  return "unknown";
}

std::size_t CcmLayout::count(ClusterKind k) const {
  return static_cast<std::size_t>(std::count(kind.begin(), kind.end(), k));
}

}  // namespace ccm
