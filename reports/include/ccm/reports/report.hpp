#pragma once
// The in-memory form of a report folder's report.json: every scene x method x animation run,
// every frame's pose, metrics and images, and the run's settings, machine and timings.
#include <ccm/reports/check_record.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ccm::reports {

inline constexpr int kReportSchemaVersion = 1;

struct FrameRecord {
  int index = 0;
  double angle_deg = 0.0;
  double time_s = 0.0;
  double frame_ms = 0.0;  // the deformer's time for this frame
  // Metric name -> value; nullopt when the validator could not define it (see null_reasons).
  std::map<std::string, std::optional<double>> metrics;
  std::map<std::string, std::string> null_reasons;
  std::map<std::string, std::string> images;  // view -> path relative to the report folder
  // A frame whose reference, deformation, validation or rendering threw is a failed frame:
  // the stage and the exception's message are kept, every metric is null (its reason names
  // the failure: no number is made up) and it has no images. Empty: the frame completed.
  std::string failed_stage;  // "reference", "deform", "validate" or "render"
  std::string error;

  bool failed() const { return !failed_stage.empty(); }
};

struct RunRecord {
  std::string scene;
  std::string method;
  std::string animation;
  std::size_t vertex_count = 0;
  std::size_t triangle_count = 0;
  std::optional<std::size_t> sample_vertices;   // vertices a user must sculpt (psd, ccm)
  std::map<std::string, std::size_t> warnings;  // counted warnings of binding and validation
  std::vector<FrameRecord> frames;

  std::string key() const { return scene + "/" + method + "/" + animation; }
};

struct ContactSheetRecord {
  std::string scene;
  std::string animation;
  std::string view;
  std::string path;
};

// The interactive 3D view of one scene x animation: a script of every method's and the
// reference's positions per frame (viewer_data.hpp), shown by index.html's WebGL viewer.
struct ViewerRecord {
  std::string scene;
  std::string animation;
  std::string path;  // relative to the report folder
};

struct StageTimes {
  double deform_s = 0.0;
  double reference_s = 0.0;  // reference shapes (shared by all methods), everything included
  // Of reference_s: tetrahedralising and factoring the elastic reference, and solving (every
  // kind). Both 0 on a warm cache: the reference was read from disk.
  double reference_mesh_s = 0.0;
  double reference_solve_s = 0.0;
  double validate_s = 0.0;
  double render_s = 0.0;
  double write_s = 0.0;
  double total_s = 0.0;
};

// The elastic reference's disk cache in this run: solved pose sequences read (hits) and
// solved and written (misses). An empty folder: the cache was off (--no-cache, or a
// reference kind that is not cached).
struct ReferenceCacheRecord {
  std::string folder;
  std::size_t hits = 0;
  std::size_t misses = 0;
};

struct MachineInfo {
  unsigned cores = 0;
  int threads = 0;
  std::string compiler;
  std::string os;
  std::map<std::string, std::string> libraries;
};

struct BenchPoint {
  std::string method;
  double vertices = 0.0;
  double vertices_per_second = 0.0;
};

// A partial report written by `run --shard K/N` (shard_plan.hpp): which part of the matrix
// it holds, and of which scenario, so that `merge` refuses parts that do not belong together.
// A rig of a library (scenario `kind = "rig_library"`) that could not be read or has no
// animation: it has no runs, and the reason is kept; the other scenes ran.
struct FailedSceneRecord {
  std::string scene;
  std::string path;
  std::string reason;
};

struct ShardMark {
  int index = 0;  // K, 1-based
  int count = 0;  // N
  std::string scenario_hash;
};

struct Report {
  int schema_version = kReportSchemaVersion;
  // "complete", "failed", or "incomplete": a merge of shards that lacks some units (named in
  // missing_units); `compare` and `baseline update` refuse it.
  std::string status = "complete";
  std::string error;                       // why a failed run failed
  std::vector<std::string> missing_units;  // "scene/method/animation", status "incomplete"
  std::optional<ShardMark> shard;          // set on a shard's partial report only
  std::vector<FailedSceneRecord> failed_scenes;
  std::string suite_version;
  std::string git_revision;
  std::string created_utc;
  std::string scenario_name;
  std::string scenario_source;
  std::string scenario_text;
  MachineInfo machine;
  StageTimes times;
  ReferenceCacheRecord reference_cache;
  std::vector<RunRecord> runs;
  std::vector<ContactSheetRecord> contact_sheets;
  std::vector<ViewerRecord> viewers;
  std::vector<CheckRecord> checks;
  std::vector<std::string> plots;  // SVG paths relative to the report folder
  std::vector<BenchPoint> bench;
  std::string bench_plot;  // SVG of vertices/s vs mesh size, when --bench was given
  std::map<std::string, std::size_t> warnings;  // run-wide counted warnings

  // Frames of every run that failed (see FrameRecord::failed_stage). The run is still
  // "complete" (every other frame was measured), but `ccm-suite run` exits non-zero.
  std::size_t failed_frame_count() const {
    std::size_t count = 0;
    for (const RunRecord& run : runs)
      for (const FrameRecord& frame : run.frames) count += frame.failed();
    return count;
  }
};

}  // namespace ccm::reports
