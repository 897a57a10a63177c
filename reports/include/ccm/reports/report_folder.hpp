#pragma once
// A report folder appears whole or not at all: everything is written into a temporary
// folder beside the target, which is renamed into place only when the run succeeded. A
// failed run renames its temporary folder to "<target>.failed" with FAILED.txt and a
// report.json whose status is "failed", so nobody mistakes it for a complete report.
#include <filesystem>
#include <string>

namespace ccm::reports {

class ReportFolder {
 public:
  // Throws InputError when `target` exists and `replace` is false (before any work is done),
  // or when the temporary folder cannot be created.
  ReportFolder(std::filesystem::path target, bool replace);
  // Removes the temporary folder if neither commit() nor fail() was called.
  ~ReportFolder();
  ReportFolder(const ReportFolder&) = delete;
  ReportFolder& operator=(const ReportFolder&) = delete;

  // Where the run writes its files until commit().
  const std::filesystem::path& staging() const { return staging_; }
  const std::filesystem::path& target() const { return target_; }

  // Moves the staging folder to the target (replacing an old one when allowed).
  void commit();
  // Writes FAILED.txt (and keeps any failed report.json already written), then renames the
  // staging folder to "<target>.failed". Returns that path. Never throws.
  std::filesystem::path fail(const std::string& reason) noexcept;
  // Removes the staging folder now (an interrupted run: nothing of it is kept; the target
  // is untouched). Never throws.
  void discard() noexcept;

 private:
  std::filesystem::path target_;
  std::filesystem::path staging_;
  bool replace_ = false;
  bool done_ = false;
};

}  // namespace ccm::reports
