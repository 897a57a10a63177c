// The shard plan: parsing K/N and the longest-processing-time deal.
#include <fmt/format.h>

#include <algorithm>
#include <ccm/core/errors.hpp>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/shard_plan.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace ccm::reports {
namespace {

bool parse_positive(std::string_view text, int& value) {
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && value >= 1;
}

}  // namespace

ShardSpec parse_shard_spec(std::string_view text) {
  const std::size_t slash = text.find('/');
  ShardSpec spec;
  if (slash == std::string_view::npos || !parse_positive(text.substr(0, slash), spec.index) ||
      !parse_positive(text.substr(slash + 1), spec.count))
    throw UsageError(
        fmt::format("--shard: '{}' is not K/N with whole numbers K and N >= 1 (e.g. 2/3)", text));
  if (spec.index > spec.count)
    throw UsageError(
        fmt::format("--shard: '{}': K must be between 1 and N ({})", text, spec.count));
  return spec;
}

void assign_shards(std::vector<WorkUnit>& units, int count) {
  // A count below 1 is a bug of the caller: parse_shard_spec rejects it in the input.
  if (count < 1) throw LogicError("assign_shards: count must be >= 1");
  std::vector<std::size_t> order(units.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // stable_sort keeps the given order among equal costs: the tie-break every shard shares.
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return units[a].cost() > units[b].cost(); });
  std::vector<double> load(static_cast<std::size_t>(count), 0.0);
  for (const std::size_t u : order) {
    // min_element returns the first of equal loads: the lowest shard index.
    const auto least = std::min_element(load.begin(), load.end());
    *least += units[u].cost();
    units[u].shard = static_cast<int>(least - load.begin()) + 1;
  }
}

std::vector<double> shard_costs(const std::vector<WorkUnit>& units, int count) {
  std::vector<double> costs(static_cast<std::size_t>(std::max(count, 0)), 0.0);
  for (const WorkUnit& unit : units)
    if (unit.shard >= 1 && unit.shard <= count)
      costs[static_cast<std::size_t>(unit.shard - 1)] += unit.cost();
  return costs;
}

namespace {

// The hints' constants. Memory: the suite's per-vertex state (run_memory_estimate.cpp) plus
// the elastic reference's tets and factorisation, doubled, on top of the program and its
// libraries. Time: a generous rate of vertex-frames per minute for one (method, animation)
// unit on two cores, so a task is not killed for running on a slow or busy node.
constexpr double kBaseMemoryMib = 1024.0;
constexpr double kBytesPerVertex = 2.0 * (8192.0 + 16384.0);
constexpr double kFrameBytesPerVertex = 2.0 * 3.0 * sizeof(double) * 2.0;
constexpr double kVertexFramesPerMinute = 5.0e5;
constexpr double kBaseMinutes = 5.0;

}  // namespace

ShardResources estimate_shard_resources(const std::vector<WorkUnit>& units, int shard) {
  ShardResources resources;
  double largest_bytes = 0.0;
  for (const WorkUnit& unit : units) {
    if (unit.shard != shard) continue;
    ++resources.units;
    resources.cost += unit.cost();
    const double vertices = static_cast<double>(unit.vertices);
    largest_bytes =
        std::max(largest_bytes, vertices * kBytesPerVertex + vertices * kFrameBytesPerVertex *
                                                                 static_cast<double>(unit.frames));
  }
  resources.memory_mib = std::ceil(kBaseMemoryMib + largest_bytes / (1024.0 * 1024.0));
  resources.time_minutes = std::ceil(kBaseMinutes + resources.cost / kVertexFramesPerMinute);
  return resources;
}

std::string fingerprint(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace ccm::reports
