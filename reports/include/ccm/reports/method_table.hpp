#pragma once
// The methods the suite knows, each listed once: the scenario's `methods = [...]`, the
// command line's `--method` choices, the method factory and the error messages that list
// the methods all read this table, so adding a method (or a CCM variant) is one row.
#include <ccm/deform/ccm.hpp>
#include <ccm/rigging/limb_layout_options.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::reports {

enum class MethodKind { kLbs, kDqs, kPsd, kCcm, kCor, kDdm };

// What a CCM variant changes in the scenario's [ccm] settings; a default-constructed value
// changes nothing (the plain "ccm").
struct CcmVariantOverrides {
  std::optional<double> alpha;              // the knot parameterisation in place of [ccm] alpha
  bool fig3_bulge = false;                  // bulge_amplitude = [ccm] fig3_bulge_amplitude
  std::optional<SplineFrame> spline_frame;  // in place of [ccm] spline_frame
  bool sample_vertices_free = false;        // the sample cluster's vertices are free
  std::optional<KnotRule> knot_rule;        // in place of [ccm] knot_rule (generated scenes only)

  bool changes_nothing() const {
    return !alpha && !fig3_bulge && !spline_frame && !sample_vertices_free && !knot_rule;
  }
};

struct MethodInfo {
  std::string_view name;  // as scenarios, the command line and report.json spell it
  MethodKind kind;
  std::string_view description;  // one line, for documentation and --help
  CcmVariantOverrides ccm;       // kind = kCcm only
};

// Every method, in report order.
std::span<const MethodInfo> method_table();
// The row of `name`; nullptr for a name that is no method.
const MethodInfo* find_method(std::string_view name);
// The names of method_table(), in its order.
const std::vector<std::string>& method_names();
// The methods that are no CCM variant (lbs, dqs, psd, ccm): what `--rig` runs by default.
const std::vector<std::string>& base_method_names();
// "lbs, dqs, psd, ...": the list error messages give after "is not a method".
std::string method_name_list();

}  // namespace ccm::reports
