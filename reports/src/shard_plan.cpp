// The shard plan: parsing K/N and the longest-processing-time deal.
#include <fmt/format.h>

#include <algorithm>
#include <ccm/reports/exit_codes.hpp>
#include <ccm/reports/shard_plan.hpp>
#include <charconv>
#include <cstdint>
#include <numeric>
#include <stdexcept>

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
  if (count < 1) throw std::invalid_argument("assign_shards: count must be >= 1");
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

std::string fingerprint(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return fmt::format("{:016x}", hash);
}

}  // namespace ccm::reports
