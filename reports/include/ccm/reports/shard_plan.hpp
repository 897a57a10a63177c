#pragma once
// Cutting a scenario's matrix into shards for `ccm-suite run --shard K/N`: the units are
// (scene, method, animation) runs, each with a cost estimate, dealt to N shards by greedy
// longest-processing-time so that one huge rig does not land beside ten others. Every shard
// computes the same plan from the same scenario, so no coordinator is needed.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ccm::reports {

struct ShardSpec {
  int index = 1;  // K, 1-based
  int count = 1;  // N
};

// "K/N" with 1 <= K <= N. Throws UsageError naming the text otherwise.
ShardSpec parse_shard_spec(std::string_view text);

struct WorkUnit {
  std::string scene;
  std::string method;
  std::string animation;
  std::size_t vertices = 0;
  std::size_t frames = 0;
  int shard = 0;  // 1-based, after assign_shards

  // The cost estimate: deforming, measuring and rendering scale with vertices x frames.
  double cost() const { return static_cast<double>(vertices) * static_cast<double>(frames); }
  std::string key() const { return scene + "/" + method + "/" + animation; }
};

// Sets every unit's shard: units in decreasing cost (ties: the order given) each go to the
// shard with the least cost so far (ties: the lowest index). Deterministic for a given
// order, which is the report's order (scene, animation, method). Throws LogicError when
// count < 1 (a caller contract: parse_shard_spec never gives one).
void assign_shards(std::vector<WorkUnit>& units, int count);

// The summed cost of each shard (index 0 is shard 1).
std::vector<double> shard_costs(const std::vector<WorkUnit>& units, int count);

// Scheduler hints for one shard (every task of an array job gets the largest): memory for
// its largest unit, wall time for the sum of its units, both with a wide margin, since a
// task that runs out of either is killed and its units are then missing from the report.
struct ShardResources {
  double cost = 0.0;
  std::size_t units = 0;
  double memory_mib = 0.0;
  double time_minutes = 0.0;
};
ShardResources estimate_shard_resources(const std::vector<WorkUnit>& units, int shard);

// 64-bit FNV-1a of `text`, as 16 hex digits: the scenario fingerprint shards carry.
std::string fingerprint(std::string_view text);

}  // namespace ccm::reports
