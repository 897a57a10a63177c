// index.html opens from disk in headless Chromium with every image and script present, and
// its screenshot is not blank.
#include <gtest/gtest.h>

#include <ccm/renderers/image_io.hpp>
#include <cstdlib>
#include <regex>
#include <set>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
namespace fs = std::filesystem;

constexpr const char* kChromium = "/usr/bin/chromium";

TEST(HtmlReport, EveryReferencedFileExistsAndNothingIsRemote) {
  const fs::path out = fresh_folder() / "report";
  ASSERT_EQ(ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--out",
                       out.string(), "--scenes", "cylinder"})
                .exit_code,
            0);
  const std::string html = read_text(out / "index.html");
  const std::regex reference(R"re((src|href)="([^"#][^"]*)")re");
  std::size_t images = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference);
       it != std::sregex_iterator(); ++it) {
    const std::string link = (*it)[2];
    // Undo the URL escaping of '+' (animation "bend+twist"); nothing else is escaped.
    std::string target;
    for (std::size_t i = 0; i < link.size(); ++i) {
      if (link.compare(i, 3, "%2B") == 0) {
        target += '+';
        i += 2;
      } else {
        target += link[i];
      }
    }
    EXPECT_NE(target.rfind("http", 0), 0u) << "remote reference " << target;
    EXPECT_TRUE(fs::exists(out / target)) << "missing " << target;
    images += (*it)[1] == "src";
  }
  EXPECT_GT(images, 10u);
  // Scripts: inline, or the 3D viewer's, copied into the report's viewer/ folder.
  std::size_t scripts = 0;
  for (std::size_t at = html.find("<script src=\""); at != std::string::npos;
       at = html.find("<script src=\"", at + 1)) {
    ++scripts;
    EXPECT_EQ(html.compare(at + 13, 7, "viewer/"), 0) << html.substr(at, 60);
  }
  EXPECT_EQ(scripts, 3u);
  EXPECT_EQ(html.find("<link"), std::string::npos);  // inline style only
}

// Headless Chromium with the flags that keep it off the network and out of the home folder.
std::string chromium(const fs::path& folder, const std::string& mode, const fs::path& page) {
  return std::string(kChromium) +
         " --headless --no-sandbox --disable-gpu --disable-background-networking "
         "--disable-component-update --disable-sync --no-first-run --window-size=1200,900 "
         "--user-data-dir='" +
         (folder / "chromium-profile").string() + "' " + mode + " 'file://" + page.string() + "'";
}

// The page's own script counts the images that failed to load once the page has loaded, and
// writes the counts on <body>; --dump-dom prints the DOM after that. Returns {images, broken}.
std::pair<int, int> image_counts(const fs::path& folder, const fs::path& page) {
  const fs::path dom = folder / "dom.html";
  const std::string command =
      chromium(folder, "--dump-dom", page) + " >'" + dom.string() + "' 2>/dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0);
  const std::string text = read_text(dom);
  std::smatch match;
  if (!std::regex_search(text, match,
                         std::regex(R"re(data-images="(\d+)" data-broken-images="(\d+)")re")))
    return {-1, -1};  // the script did not run
  return {std::stoi(match[1]), std::stoi(match[2])};
}

TEST(HtmlReport, OpensInHeadlessChromiumWithNoMissingFileAndIsNotBlank) {
  if (!fs::exists(kChromium))
    GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh test)";
  const fs::path folder = fresh_folder();
  const fs::path out = folder / "report";
  ASSERT_EQ(ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--out",
                       out.string(), "--scenes", "cylinder"})
                .exit_code,
            0);
  const auto [images, broken] = image_counts(folder, out / "index.html");
  EXPECT_GT(images, 10);  // also proves the inline script ran without an error
  EXPECT_EQ(broken, 0);

  const fs::path shot = folder / "screenshot.png";
  const std::string command =
      chromium(folder, "--screenshot='" + shot.string() + "'", out / "index.html") +
      " >/dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  ASSERT_TRUE(fs::exists(shot));
  const render::Image image = render::read_image(shot);
  ASSERT_FALSE(image.empty());
  // Not blank: many distinct colours (text, table borders, pictures), not one background.
  std::set<int> colours;
  for (int y = 0; y < image.height; y += 3)
    for (int x = 0; x < image.width; x += 3) {
      const render::Rgb c = image.at(x, y);
      colours.insert(static_cast<int>(c[0] * 15) * 256 + static_cast<int>(c[1] * 15) * 16 +
                     static_cast<int>(c[2] * 15));
    }
  EXPECT_GT(colours.size(), 8u);
}

TEST(HtmlReport, ChromiumSeesAMissingImage) {
  // The check above must be able to fail: delete a picture and count again.
  if (!fs::exists(kChromium)) GTEST_SKIP() << "chromium not installed";
  const fs::path folder = fresh_folder();
  const fs::path out = folder / "report";
  ASSERT_EQ(ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--out",
                       out.string(), "--scenes", "cylinder", "--methods", "lbs"})
                .exit_code,
            0);
  fs::remove(out / "images/cylinder/bend/lbs/side_000.png");
  EXPECT_EQ(image_counts(folder, out / "index.html").second, 1);
}

}  // namespace
}  // namespace ccm::reports
