// libFuzzer target: ccm::reports::parse_scenario (reports/src/scenario.cpp, toml++) on the
// input as scenario text. A ScenarioError is the expected answer to bad input; anything else
// escaping, a sanitizer report, or an accepted scenario outside the documented ranges is a
// finding.
#include <ccm/reports/scenario.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "fuzz_input.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_scenario: %s\n", what);
  std::abort();
}

void check_ranges(const ccm::reports::Scenario& s) {
  using ccm::reports::SceneKind;
  if (s.methods.empty() || s.scenes.empty()) finding("no method or no scene was accepted");
  for (const auto& scene : s.scenes) {
    if (scene.name.empty()) finding("an unnamed scene was accepted");
    if (scene.kind != SceneKind::kRig && (scene.rings < 4 || scene.segments < 4))
      finding("a scene resolution out of range was accepted");
    for (const auto* sweep : {&scene.bend, &scene.twist})
      if (!(sweep->step_deg > 0.0) || !std::isfinite(sweep->first_deg) ||
          !std::isfinite(sweep->last_deg))
        finding("a bad angle sweep was accepted");
  }
  if (s.images.width < 8 || s.images.width > 8192 || s.images.height < 8 || s.images.height > 8192)
    finding("an image size out of range was accepted");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    check_ranges(ccm::reports::parse_scenario(text, "fuzz.toml"));
  } catch (const ccm::reports::ScenarioError& e) {
    // Rejected with a message naming the line and key: the right answer to bad input.
    ccm::fuzz::trace_rejection(e);
  }
  return 0;
}
