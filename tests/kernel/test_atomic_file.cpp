#include <gtest/gtest.h>

#include <ccm/core/errors.hpp>
#include <ccm/util/atomic_file.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace ccm {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "ccm_atomic_file_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove_all(p);
  return p;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, ReplacesAnExistingFileOnlyWhenAsked) {
  const fs::path target = scratch("kept.txt");
  write_text_atomically(target, "first", Overwrite::kNo);
  try {
    write_text_atomically(target, "second", Overwrite::kNo);
    FAIL() << "replaced without being asked";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_all(target), "first");
  write_text_atomically(target, "second", Overwrite::kYes);
  EXPECT_EQ(read_all(target), "second");
}

TEST(AtomicFile, AWriterThatThrowsLeavesNeitherATemporaryNorAChangedTarget) {
  const fs::path folder = scratch("throwing");
  fs::create_directories(folder);
  const fs::path target = folder / "frame.png";
  write_text_atomically(target, "whole", Overwrite::kNo);
  EXPECT_THROW(write_atomically(target, Overwrite::kYes,
                                [](const fs::path& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw InputError("the writer failed half way");
                                }),
               InputError);
  EXPECT_EQ(read_all(target), "whole");
  EXPECT_EQ(files_in(folder), 1u) << "the temporary was left behind";
}

TEST(AtomicFile, AFailedRenameReportsTheSystemsReason) {
  // A non-empty folder where the file should go: the writer succeeds, the rename cannot.
  const fs::path folder = scratch("renaming");
  const fs::path target = folder / "occupied";
  fs::create_directories(target / "inside");
  try {
    write_text_atomically(target, "text", Overwrite::kYes);
    FAIL() << "renamed onto a non-empty folder";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(target.string()), std::string::npos) << message;
    EXPECT_NE(message.find("cannot move the finished file into place"), std::string::npos)
        << message;
    // The reason is the rename's, not that of the clean-up after it.
    EXPECT_EQ(message.find("Success"), std::string::npos) << message;
  }
  EXPECT_EQ(files_in(folder), 1u) << "the temporary was left behind";
}

TEST(AtomicFile, ForceFlagMapsToOverwrite) {
  static_assert(overwrite_if(true) == Overwrite::kYes);
  static_assert(overwrite_if(false) == Overwrite::kNo);
  EXPECT_EQ(overwrite_if(true), Overwrite::kYes);
}

}  // namespace
}  // namespace ccm
