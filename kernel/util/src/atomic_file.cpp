#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <ccm/core/errors.hpp>
#include <ccm/util/atomic_file.hpp>
#include <fstream>

namespace ccm {
namespace fs = std::filesystem;

namespace {
fs::path temporary_beside(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const auto name = fmt::format(".{}.tmp-{}-{}{}", target.stem().string(), ::getpid(), counter++,
                                target.extension().string());
  return target.parent_path() / name;
}
}  // namespace

void write_atomically(const fs::path& target, Overwrite overwrite,
                      const std::function<void(const fs::path&)>& write) {
  std::error_code ec;
  if (overwrite == Overwrite::kNo && fs::exists(target, ec))
    throw InputError(
        fmt::format("{}: already exists (pass --force to replace it)", target.string()));
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    throw InputError(fmt::format("{}: cannot create folder {}: {}", target.string(),
                                 folder.string(), ec ? ec.message() : "not a directory"));
  const fs::path tmp = temporary_beside(target);
  try {
    write(tmp);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  if (!fs::exists(tmp, ec))
    throw InputError(fmt::format("{}: the writer produced no file", target.string()));
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignored;  // the rename's error is the one to report
    fs::remove(tmp, ignored);
    throw InputError(fmt::format("{}: cannot move the finished file into place: {}",
                                 target.string(), ec.message()));
  }
}

void write_text_atomically(const fs::path& target, std::string_view contents, Overwrite overwrite) {
  write_atomically(target, overwrite, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) throw InputError(fmt::format("{}: write failed", tmp.string()));
  });
}

}  // namespace ccm
