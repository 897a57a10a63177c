#pragma once
// The stages every frame of a run goes through, and the test seam at their start. A frame
// fails at the first stage that throws (see FrameRecord::failed_stage); the rest of the
// matrix still runs.
#include <cstddef>
#include <functional>
#include <string_view>

namespace ccm::reports {

enum class FrameStage { kReference, kDeform, kValidate, kRender };

// The name report.json uses: "reference", "deform", "validate", "render".
constexpr const char* to_string(FrameStage stage) {
  switch (stage) {
    case FrameStage::kReference:
      return "reference";
    case FrameStage::kDeform:
      return "deform";
    case FrameStage::kValidate:
      return "validate";
    case FrameStage::kRender:
      return "render";
  }
  return "unknown";
}

// Which frame enters which stage.
struct FrameStageEvent {
  std::string_view scene;
  std::string_view animation;
  std::string_view method;  // empty at the reference stage (it is shared by every method)
  std::size_t frame = 0;
  FrameStage stage = FrameStage::kReference;
};

// Called at the start of a stage of a frame, from worker threads in the parallel stages (it
// must be thread-safe). Whatever it throws fails that frame exactly as a throwing stage
// would, which is how tests inject faults; the command-line program never sets one.
using FrameStageHook = std::function<void(const FrameStageEvent&)>;

}  // namespace ccm::reports
