// index.html's 3D viewer in headless Chromium (WebGL on SwiftShader): it loads its scripts and
// data from the report folder alone (the folder is moved first), draws the meshes, and its
// pose slider changes the picture; with three.js missing it says so instead of drawing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <regex>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
namespace fs = std::filesystem;

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr int kCanvasPixels = 960 * 420;

// The data-viewer-* attributes the viewer writes on <body>, after Chromium ran the page.
std::map<std::string, std::string> viewer_state(const fs::path& folder, const fs::path& page,
                                                const std::string& fragment) {
  const fs::path dom = folder / "dom.html";
  const std::string command =
      std::string(kChromium) +
      " --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--no-first-run --virtual-time-budget=15000 --user-data-dir='" +
      (folder / "chromium-profile").string() + "' --dump-dom 'file://" + page.string() + "#" +
      fragment + "' >'" + dom.string() + "' 2>/dev/null";
  EXPECT_EQ(std::system(command.c_str()), 0);
  const std::string text = read_text(dom);
  std::map<std::string, std::string> state;
  const std::regex attribute(R"re(data-viewer-([a-z-]+)="([^"]*)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), attribute);
       it != std::sregex_iterator(); ++it)
    state[(*it)[1]] = (*it)[2];
  return state;
}

class Viewer : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kChromium))
      GTEST_SKIP() << "chromium not installed (scripts/install-deps.sh test): the 3D viewer "
                      "is not tested";
    if (!fs::exists("/usr/share/javascript/three/three.min.js") && !std::getenv("CCM_THREE_JS_DIR"))
      GTEST_SKIP() << "libjs-three not installed (scripts/install-deps.sh): the report has no "
                      "3D viewer";
    folder_ = fresh_folder();
    const auto run =
        ccm_suite({"--quiet", "run", "--scenario", testing::smoke_scenario().string(), "--out",
                   (folder_ / "written").string(), "--scenes", "cylinder", "--methods", "lbs,ccm"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    // Opened from somewhere else than where it was written: nothing may point back.
    report_ = folder_ / "moved";
    fs::rename(folder_ / "written", report_);
  }
  fs::path folder_, report_;
};

TEST_F(Viewer, DrawsTheMeshesAndTheSliderChangesThePicture) {
  auto state = viewer_state(folder_, report_ / "index.html",
                            "view3d=cylinder/bend&frame=0&left=lbs&right=ccm&selftest=2");
  ASSERT_EQ(state["ready"], "yes")
      << "the viewer did not finish (state: " << state.size() << " attributes)";
  EXPECT_EQ(state.count("errors"), 0u) << state["errors"] << " script errors";
  EXPECT_EQ(state["frame"], "0");
  // Both halves show a limb: a good part of the canvas is not background.
  EXPECT_GT(std::stoi(state["covered"]), kCanvasPixels / 20);
  EXPECT_EQ(state["slider-frame"], "2");
  EXPECT_GT(std::stoi(state["slider-covered"]), kCanvasPixels / 20);
  EXPECT_NE(state["hash"], state["slider-hash"]) << "the slider did not change the picture";
}

TEST_F(Viewer, SaysSoWhenThreeJsIsMissing) {
  fs::remove(report_ / "viewer/three.min.js");
  auto state = viewer_state(folder_, report_ / "index.html", "view3d=cylinder/bend");
  EXPECT_EQ(state["ready"], "no-three");
  EXPECT_EQ(state.count("covered"), 0u);
}

}  // namespace
}  // namespace ccm::reports
