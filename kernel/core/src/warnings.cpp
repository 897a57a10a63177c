#include <ccm/core/warnings.hpp>

namespace ccm {

void WarningLog::add(const std::string& kind, const std::string& detail) {
  const std::size_t seen = ++counts_[kind];
  if (seen <= kMaxExamplesPerKind) examples_.push_back(kind + ": " + detail);
}

void WarningLog::merge(const WarningLog& other) {
  for (const auto& [kind, n] : other.counts_) counts_[kind] += n;
  examples_.insert(examples_.end(), other.examples_.begin(), other.examples_.end());
}

std::size_t WarningLog::count(const std::string& kind) const {
  const auto it = counts_.find(kind);
  return it == counts_.end() ? 0 : it->second;
}

std::size_t WarningLog::total() const {
  std::size_t n = 0;
  for (const auto& [kind, c] : counts_) n += c;
  return n;
}

}  // namespace ccm
