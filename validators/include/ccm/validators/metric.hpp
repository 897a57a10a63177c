#pragma once
// One measured number, or the reason it could not be measured. A validator never reports a
// silently wrong number: when a metric is undefined (open mesh, degenerate faces, no
// reference shape, ...) its value is empty and `reason` says why; report.json writes null.
#include <optional>
#include <string>

namespace ccm::validators {

struct Metric {
  std::optional<double> value;
  // Empty when the value is plain. Set with no value: why it is undefined. Set beside a
  // value: a caveat the reader needs (e.g. the signed volume of a self-intersecting surface).
  std::string reason;

  static Metric of(double v, std::string caveat = {}) { return {v, std::move(caveat)}; }
  static Metric undefined(std::string why) { return {std::nullopt, std::move(why)}; }
  bool defined() const { return value.has_value(); }
};

}  // namespace ccm::validators
