// A report folder links everything relatively: copied, moved or archived (and with its
// baseline gone), every picture, plot, script and page it names is still inside it.
#include <gtest/gtest.h>

#include <regex>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
using testing::write_text;
namespace fs = std::filesystem;

// The smoke scenario's cylinder with CCM's world-space chains at `tension` (a change of
// tension changes CCM's pictures, so compare has image differences to show).
fs::path scenario(const fs::path& folder, const std::string& name, double tension) {
  std::string text = read_text(testing::smoke_scenario());
  text = text.substr(0, text.find("[[scene]]\nname = \"arm\""));
  text += "[ccm]\ntension = " + std::to_string(tension) +
          "\nspline_frame = \"world\"\n[images]\nwidth = 48\nheight = 48\n";
  write_text(folder / name, text);
  return folder / name;
}

// Every src/href of the page (but in-page anchors), URL escapes of the report undone.
std::vector<std::string> links(const std::string& html) {
  std::vector<std::string> out;
  const std::regex link(R"re((src|href)="([^"#][^"]*)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it) {
    std::string target = (*it)[2];
    for (const auto& [escaped, plain] : {std::pair{"%2B", "+"}, std::pair{"%20", " "}})
      for (std::size_t at; (at = target.find(escaped)) != std::string::npos;)
        target.replace(at, 3, plain);
    out.push_back(target);
  }
  return out;
}

TEST(PortableLinks, MovedReportWithItsBaselineGoneKeepsEveryLink) {
  const fs::path folder = fresh_folder();
  const fs::path baseline = folder / "baseline";
  const fs::path current = folder / "current";
  for (const auto& [out, tension] : {std::pair{baseline, -0.5}, std::pair{current, 0.5}}) {
    const auto run =
        ccm_suite({"--quiet", "run", "--scenario",
                   scenario(folder, out.filename().string() + ".toml", tension).string(), "--out",
                   out.string(), "--methods", "lbs,ccm"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  const auto compared = ccm_suite({"compare", baseline.string(), current.string()});
  ASSERT_EQ(compared.exit_code, 1) << compared.out << compared.err;  // CCM's images changed

  const fs::path moved = folder / "archive" / "moved-report";
  fs::create_directories(moved.parent_path());
  fs::rename(current, moved);
  fs::remove_all(baseline);
  const std::string html = read_text(moved / "index.html");
  ASSERT_NE(html.find("compare/baseline/"), std::string::npos);  // the baseline's pictures
  EXPECT_EQ(html.find("file:"), std::string::npos);
  std::size_t count = 0;
  for (const std::string& target : links(html)) {
    ++count;
    EXPECT_FALSE(fs::path(target).is_absolute()) << target;
    EXPECT_EQ(target.find(".."), std::string::npos) << target;  // never outside the folder
    EXPECT_EQ(target.find("://"), std::string::npos) << target;
    EXPECT_TRUE(fs::exists(moved / target)) << "missing after the move: " << target;
  }
  EXPECT_GT(count, 20u);
}

}  // namespace
}  // namespace ccm::reports
