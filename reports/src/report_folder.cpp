#include <fmt/format.h>
#include <unistd.h>

#include <ccm/core/errors.hpp>
#include <ccm/reports/report_folder.hpp>
#include <ccm/util/atomic_file.hpp>

namespace ccm::reports {

namespace fs = std::filesystem;

namespace {

fs::path sibling(const fs::path& target, const std::string& suffix) {
  return target.parent_path() / (target.filename().string() + suffix);
}

}  // namespace

ReportFolder::ReportFolder(fs::path target, bool replace) : replace_(replace) {
  // Normalise "out/report/" to "out/report" so the siblings land beside it, not inside.
  target_ = fs::absolute(target).lexically_normal();
  if (!target_.has_filename()) target_ = target_.parent_path();
  std::error_code ec;
  if (fs::exists(target_, ec) && !replace_)
    throw InputError(fmt::format(
        "{}: already exists; pass --force to replace it (the old report is kept until the new "
        "one is complete)",
        target_.string()));
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec))
    throw InputError(fmt::format("{}: exists and is not a folder", target_.string()));
  staging_ = sibling(target_, fmt::format(".partial-{}", ::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directories(staging_, ec);
  if (ec)
    throw InputError(fmt::format("{}: cannot create the report's temporary folder: {}",
                                 staging_.string(), ec.message()));
}

ReportFolder::~ReportFolder() {
  if (done_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void ReportFolder::commit() {
  std::error_code ec;
  const fs::path old = sibling(target_, fmt::format(".old-{}", ::getpid()));
  if (fs::exists(target_, ec)) {
    if (!replace_) throw InputError(fmt::format("{}: appeared during the run", target_.string()));
    fs::rename(target_, old, ec);
    if (ec)
      throw InputError(
          fmt::format("{}: cannot move the old report aside: {}", target_.string(), ec.message()));
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    std::error_code restore;
    if (fs::exists(old, restore)) fs::rename(old, target_, restore);
    throw InputError(fmt::format("{}: cannot move the new report into place: {}", target_.string(),
                                 ec.message()));
  }
  done_ = true;
  fs::remove_all(old, ec);
  // A previous failed run's leftovers would contradict the new complete report.
  fs::remove_all(sibling(target_, ".failed"), ec);
}

void ReportFolder::discard() noexcept {
  if (done_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  done_ = !ec;
}

fs::path ReportFolder::fail(const std::string& reason) noexcept {
  const fs::path failed = sibling(target_, ".failed");
  try {
    write_text_atomically(
        staging_ / "FAILED.txt",
        fmt::format("This ccm-suite run FAILED; the report is incomplete.\n{}\n", reason),
        Overwrite::kYes);
    std::error_code ec;
    fs::remove_all(failed, ec);
    fs::rename(staging_, failed, ec);
    done_ = !ec;
    return ec ? staging_ : failed;
  } catch (...) {
    return staging_;
  }
}

}  // namespace ccm::reports
