// [checks] (the limit checks and their expected failures) and [[claim]] of a scenario.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <ccm/reports/method_table.hpp>
#include <set>

#include "scenario_reader.hpp"

namespace ccm::reports {
namespace detail {
namespace {

// `from`, `through` (degrees for sweeps, seconds for clips) and `animations` of a check or
// claim table.
void read_frame_range(TableReader& reader, FrameRange& range) {
  reader.get_double("from", range.from);
  reader.get_double("through", range.through);
  reader.get_strings("animations", range.animations);
  require(reader, "through", range.through >= range.from, "must be >= from");
}

// [checks.<name>]: `max` (the limit), `enabled = false` to drop a check the defaults set,
// and the frame range.
void read_limit_check(TableReader& checks, const std::string& name, LimitCheck& check) {
  const toml::table* table = checks.get_table(name);
  if (!table) return;
  TableReader reader(*table, checks.key_path(name), checks.source());
  double max = check.max.value_or(0.0);
  if (reader.get_double("max", max)) check.max = max;
  bool enabled = true;
  reader.get_bool("enabled", enabled);
  if (!enabled) check.max.reset();
  require(reader, "max", !check.max || *check.max >= 0.0, "must be >= 0");
  read_frame_range(reader, check.range);
  reader.reject_unknown_keys();
}

}  // namespace

void require_known_methods(TableReader& reader, std::string_view key,
                           const std::vector<std::string>& methods) {
  for (const std::string& method : methods)
    require(reader, key, find_method(method) != nullptr,
            fmt::format("'{}' is not a method ({})", method, method_name_list()));
}

void read_checks(const toml::table& table, const std::string& source, CheckSettings& checks) {
  TableReader reader(table, "checks", source);
  // The flat limits of earlier versions: say where they went instead of "unknown key".
  for (const auto& [old_key, new_table] :
       {std::pair{"max_volume_loss", "volume"},
        std::pair{"max_self_intersection_frames", "self_intersection_frames"},
        std::pair{"max_rms_to_reference", "distance_to_reference"}})
    if (const toml::node* node = reader.find(old_key))
      reader.fail(*node, reader.key_path(old_key),
                  fmt::format("replaced by [checks.{}] max = ... (docs/reports.md)", new_table));
  for (const std::string& name : limit_check_names())
    read_limit_check(reader, name, limit_check(checks, name));
  if (const toml::array* expected = reader.get_array_of_tables("expected")) {
    for (std::size_t i = 0; i < expected->size(); ++i) {
      TableReader item(*(*expected)[i].as_table(), fmt::format("checks.expected[{}]", i), source);
      ExpectedFailure entry;
      if (!item.get_string("check", entry.check)) item.fail_here("missing key 'check'");
      if (!item.get_string("method", entry.method)) item.fail_here("missing key 'method'");
      if (!item.get_string("reason", entry.reason)) item.fail_here("missing key 'reason'");
      item.get_string("scene", entry.scene);
      const auto& names = limit_check_names();
      require(item, "check", std::find(names.begin(), names.end(), entry.check) != names.end(),
              fmt::format("'{}' is not a limit check ({}); claims and the frames and finite "
                          "checks are never expected to fail",
                          entry.check, fmt::join(names, ", ")));
      require_known_methods(item, "method", {entry.method});
      require(item, "reason", !entry.reason.empty(), "must say why the failure is expected");
      item.reject_unknown_keys();
      checks.expected.push_back(entry);
    }
  }
  reader.reject_unknown_keys();
}

ClaimSpec read_claim(const toml::table& table, std::size_t index, const std::string& source) {
  TableReader reader(table, fmt::format("claim[{}]", index), source);
  ClaimSpec claim;
  if (!reader.get_string("id", claim.id)) reader.fail_here("missing key 'id'");
  require(reader, "id",
          !claim.id.empty() && std::all_of(claim.id.begin(), claim.id.end(),
                                           [](char c) {
                                             return (c >= 'a' && c <= 'z') ||
                                                    (c >= '0' && c <= '9') || c == '_';
                                           }),
          "must be a non-empty name of a-z, 0-9 and _");
  if (!reader.get_string("statement", claim.statement)) reader.fail_here("missing key 'statement'");
  std::string kind;
  if (!reader.get_string("kind", kind)) reader.fail_here("missing key 'kind'");
  const std::optional<ClaimKind> parsed = claim_kind_from_string(kind);
  require(reader, "kind", parsed.has_value(),
          fmt::format("'{}' is not a claim kind (volume_kept, fewer_sample_vertices, "
                      "less_collapse, cusp, volume_like, smoother_joint)",
                      kind));
  claim.kind = *parsed;
  if (!reader.get_strings("methods", claim.methods)) reader.fail_here("missing key 'methods'");
  require(reader, "methods", !claim.methods.empty(), "must not be empty");
  require_known_methods(reader, "methods", claim.methods);
  if (reader.get_string("against", claim.against))
    require_known_methods(reader, "against", {claim.against});
  reader.get_strings("scenes", claim.scenes);
  read_frame_range(reader, claim.range);
  switch (claim.kind) {
    case ClaimKind::kVolumeKept:
      reader.get_double("max_loss", claim.max_loss);
      require(reader, "max_loss", claim.max_loss >= 0.0, "must be >= 0");
      break;
    case ClaimKind::kFewerSampleVertices:
      reader.get_int("max_vertices", claim.max_vertices);
      require(reader, "max_vertices", claim.max_vertices >= 0, "must be >= 0");
      break;
    case ClaimKind::kLessCollapse:
      require(reader, "against", !claim.against.empty(),
              "a less_collapse claim needs the method it is compared with");
      break;
    case ClaimKind::kCusp:
      reader.get_double("min_dihedral_deg", claim.min_dihedral_deg);
      reader.get_int("max_extra_pairs", claim.max_extra_pairs);
      require(reader, "min_dihedral_deg",
              claim.min_dihedral_deg >= 0.0 && claim.min_dihedral_deg <= 180.0,
              "must lie in [0, 180]");
      require(reader, "max_extra_pairs", claim.max_extra_pairs >= 0, "must be >= 0");
      break;
    case ClaimKind::kVolumeLike:
      reader.get_double("max_loss", claim.max_loss);
      require(reader, "max_loss", claim.max_loss >= 0.0, "must be >= 0");
      require(reader, "against", !claim.against.empty(),
              "a volume_like claim needs the method it is compared with");
      break;
    case ClaimKind::kSmootherJoint:
      require(reader, "against", !claim.against.empty(),
              "a smoother_joint claim needs the method it is compared with");
      break;
  }
  if (claim.kind == ClaimKind::kFewerSampleVertices)
    require(reader, "against", !claim.against.empty(),
            "a fewer_sample_vertices claim needs the method it is compared with");
  reader.reject_unknown_keys();
  return claim;
}

}  // namespace detail

const std::vector<std::string>& limit_check_names() {
  static const std::vector<std::string> names{"volume", "self_intersection_frames",
                                              "distance_to_reference", "volume_loss_vs_lbs",
                                              "self_intersections_vs_reference"};
  return names;
}

LimitCheck& limit_check(CheckSettings& settings, std::string_view name) {
  if (name == "volume") return settings.volume;
  if (name == "self_intersection_frames") return settings.self_intersection_frames;
  if (name == "distance_to_reference") return settings.distance_to_reference;
  if (name == "volume_loss_vs_lbs") return settings.volume_loss_vs_lbs;
  if (name == "self_intersections_vs_reference") return settings.self_intersections_vs_reference;
  throw LogicError(fmt::format("no limit check named '{}'", name));
}

const LimitCheck& limit_check(const CheckSettings& settings, std::string_view name) {
  return limit_check(const_cast<CheckSettings&>(settings), name);
}

const char* to_string(ClaimKind kind) {
  switch (kind) {
    case ClaimKind::kVolumeKept:
      return "volume_kept";
    case ClaimKind::kFewerSampleVertices:
      return "fewer_sample_vertices";
    case ClaimKind::kLessCollapse:
      return "less_collapse";
    case ClaimKind::kCusp:
      return "cusp";
    case ClaimKind::kVolumeLike:
      return "volume_like";
    case ClaimKind::kSmootherJoint:
      return "smoother_joint";
  }
  return "?";
}

std::optional<ClaimKind> claim_kind_from_string(std::string_view name) {
  for (ClaimKind kind :
       {ClaimKind::kVolumeKept, ClaimKind::kFewerSampleVertices, ClaimKind::kLessCollapse,
        ClaimKind::kCusp, ClaimKind::kVolumeLike, ClaimKind::kSmootherJoint})
    if (name == to_string(kind)) return kind;
  return std::nullopt;
}

}  // namespace ccm::reports
