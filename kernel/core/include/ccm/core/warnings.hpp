#pragma once
// Counted warnings: degenerate input the suite handles with a defined result but wants the
// user to know about (normalised weights, coincident spline knots, ...). Reports show counts.
#include <map>
#include <string>
#include <vector>

namespace ccm {

class WarningLog {
 public:
  // `kind` is a stable key (e.g. "weights_normalised"); `detail` is one human-readable line.
  void add(const std::string& kind, const std::string& detail);
  void merge(const WarningLog& other);

  std::size_t count(const std::string& kind) const;
  std::size_t total() const;
  const std::map<std::string, std::size_t>& counts() const { return counts_; }
  // The first few details of each kind (capped, so a million-vertex mesh stays readable).
  const std::vector<std::string>& examples() const { return examples_; }

 private:
  static constexpr std::size_t kMaxExamplesPerKind = 5;
  std::map<std::string, std::size_t> counts_;
  std::vector<std::string> examples_;
};

}  // namespace ccm
