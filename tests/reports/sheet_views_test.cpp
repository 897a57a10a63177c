// The report's pictures a reviewer opens: sheets of a few evenly chosen columns with the
// reference as a row, views framed on the animation's box, close-ups of the moving joint and
// heat maps painted on the surface.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <ccm/io/rig_export.hpp>
#include <ccm/renderers/image_io.hpp>
#include <ccm/reports/joint_focus.hpp>
#include <ccm/reports/report_json.hpp>
#include <ccm/reports/sheet_columns.hpp>
#include <ccm/reports/vertex_heat.hpp>
#include <ccm/scenes/arm_scene.hpp>
#include <ccm/scenes/cylinder_scene.hpp>
#include <map>
#include <set>

#include "report_test_support.hpp"

namespace ccm::reports {
namespace {

using testing::ccm_suite;
using testing::fresh_folder;
using testing::read_text;
using testing::write_text;
namespace fs = std::filesystem;

TEST(SheetColumns, AtMostEightEvenlySpreadWithFirstAndLast) {
  EXPECT_TRUE(sheet_columns(0).empty());
  EXPECT_EQ(sheet_columns(1), (std::vector<std::size_t>{0}));
  EXPECT_EQ(sheet_columns(5), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  // The default sweeps: 0-150 in 10s at every 30 degrees, 0-180 in 15s at every 30.
  EXPECT_EQ(sheet_columns(16), (std::vector<std::size_t>{0, 3, 6, 9, 12, 15}));
  EXPECT_EQ(sheet_columns(13), (std::vector<std::size_t>{0, 2, 4, 6, 8, 10, 12}));
  // A 40-frame clip: 8 columns (39 has no stride giving 6 to 8 columns), nearest to even.
  EXPECT_EQ(sheet_columns(40), (std::vector<std::size_t>{0, 6, 11, 17, 22, 28, 33, 39}));
  for (std::size_t n = 2; n <= 200; ++n) {
    const std::vector<std::size_t> c = sheet_columns(n);
    ASSERT_LE(c.size(), kMaxSheetColumns) << n;
    ASSERT_GE(c.size(), std::min<std::size_t>(n, 6)) << n;
    EXPECT_EQ(c.front(), 0u) << n;
    EXPECT_EQ(c.back(), n - 1) << n;
    std::size_t smallest = n, largest = 0;
    for (std::size_t i = 1; i < c.size(); ++i) {
      ASSERT_GT(c[i], c[i - 1]) << n;
      smallest = std::min(smallest, c[i] - c[i - 1]);
      largest = std::max(largest, c[i] - c[i - 1]);
    }
    EXPECT_LE(largest - smallest, 1u) << n;  // evenly spread
  }
}

TEST(VertexHeat, DistancesAndStrainOfKnownMotions) {
  const Scene scene = make_cylinder_scene({.rings = 6, .segments = 8});
  const Mesh& bind = scene.rig.bind_mesh;
  std::vector<Vec3> moved = bind.positions, scaled = bind.positions;
  for (Vec3& p : moved) p += Vec3(0.3, 0.4, 0.0);
  for (Vec3& p : scaled) p *= 1.1;
  // A translation across the tube: the vertices nearest the move's direction are its full
  // length (0.5 / 2) from the other surface, the ones it slides along much nearer.
  const std::vector<double> across = vertex_surface_distances(bind, moved, bind.positions, 2.0);
  EXPECT_LE(*std::max_element(across.begin(), across.end()), 0.25 + 1e-12);
  EXPECT_LT(*std::min_element(across.begin(), across.end()), 0.2);
  // Along the axis by less than a ring's spacing: the tube's side vertices stay on the other
  // tube's surface (0), unlike their vertex-to-vertex distance (0.05 / 2).
  std::vector<Vec3> slid = bind.positions;
  for (Vec3& p : slid) p += Vec3(0.05, 0.0, 0.0);
  const std::vector<double> along = vertex_surface_distances(bind, slid, bind.positions, 2.0);
  std::size_t on_surface = 0;
  for (double d : along) on_surface += d < 1e-12;
  EXPECT_GE(on_surface, bind.vertex_count() / 2);
  for (double s : vertex_edge_strain(bind, moved)) EXPECT_NEAR(s, 0.0, 1e-12);  // rigid
  for (double s : vertex_edge_strain(bind, scaled)) EXPECT_NEAR(s, 0.1, 1e-12);
  // One vertex pulled out: its own edges strain, a vertex far away does not.
  std::vector<Vec3> pulled = bind.positions;
  pulled[0] += Vec3(0.0, 0.0, 0.5);
  const std::vector<double> strain = vertex_edge_strain(bind, pulled);
  EXPECT_GT(strain[0], 0.01);
  EXPECT_EQ(strain.back(), 0.0);
  EXPECT_THROW(vertex_surface_distances(bind, moved, std::vector<Vec3>(3), 1.0), InputError);
  EXPECT_THROW(vertex_surface_distances(bind, moved, bind.positions, 0.0), InputError);
  EXPECT_THROW(vertex_edge_strain(bind, std::vector<Vec3>(3)), InputError);
  EXPECT_DOUBLE_EQ(nice_scale_max(0.37), 0.4);
  EXPECT_DOUBLE_EQ(nice_scale_max(1.39), 2.0);
  EXPECT_DOUBLE_EQ(nice_scale_max(6.5), 8.0);
  EXPECT_DOUBLE_EQ(nice_scale_max(0.05), 0.05);
  EXPECT_DOUBLE_EQ(nice_scale_max(0.0), 1e-6);
}

TEST(JointFocus, TheJointThatMovesMostAndItsNeighbourhood) {
  const Scene arm = make_arm_scene({.rings = 24, .segments = 12});
  const Rig& rig = arm.rig;
  const auto name_of = [&](const std::string& animation) {
    const std::optional<std::size_t> j = most_moving_joint(rig, *arm.find_animation(animation));
    return j ? rig.joints[*j].name : std::string("none");
  };
  EXPECT_EQ(name_of("bend"), "elbow");
  EXPECT_EQ(name_of("twist"), "wrist");
  Animation rest{"rest", {Frame{0.0, 0.0, Pose::identity(rig.skeleton.bone_count())}}};
  EXPECT_FALSE(most_moving_joint(rig, rest));

  const Joint& elbow = rig.joints[*most_moving_joint(rig, *arm.find_animation("bend"))];
  const std::vector<std::uint32_t> near = joint_neighbourhood(rig, elbow);
  ASSERT_FALSE(near.empty());
  EXPECT_LT(near.size(), rig.bind_mesh.vertex_count() / 2);
  for (std::uint32_t v : near)
    EXPECT_LE((rig.bind_mesh.positions[v] - elbow.centre).norm(),
              1.25 * elbow.bind_radius + elbow.region_half_width + 1e-12);
}

// The report of a cylinder bent 0-150 degrees in steps of 10 (16 frames), LBS only.
class SweepReport : public ::testing::Test {
 protected:
  // Each test runs the report in a folder of its own: ctest runs them as parallel processes.
  void SetUp() override {
    folder_ = fresh_folder();
    std::string text = read_text(testing::smoke_scenario());
    text = text.substr(0, text.find("[[scene]]\nname = \"arm\""));
    const std::string from = "last_deg = 120.0, step_deg = 60.0";
    text.replace(text.find(from), from.size(), "last_deg = 150.0, step_deg = 10.0");
    // The sheet needs a reference at every column through 150 degrees: the surface ARAP one
    // (the elastic reference's soft elbow does not converge past 120, docs/validators.md).
    text = text.substr(0, text.find("[reference]"));
    text += "[reference]\nkind = \"surface_arap\"\n[images]\nwidth = 96\nheight = 96\n";
    write_text(folder_ / "sweep.toml", text);
    const testing::CommandResult result =
        ccm_suite({"--quiet", "run", "--scenario", (folder_ / "sweep.toml").string(), "--out",
                   (folder_ / "report").string(), "--methods", "lbs"});
    ASSERT_EQ(result.exit_code, 0) << result.err;
  }

  fs::path images() const { return folder_ / "report/images/cylinder/bend"; }

  // Pixels unlike the picture's most frequent colour (the background), and their box.
  struct Coverage {
    double fraction = 0.0;
    int x0 = 1 << 20, y0 = 1 << 20, x1 = -1, y1 = -1;
    int width = 0, height = 0;
  };
  static Coverage coverage(const fs::path& path) {
    const render::Image image = render::read_image(path);
    std::map<std::array<int, 3>, int> counts;
    auto key = [&](int x, int y) {
      const render::Rgb c = image.at(x, y);
      return std::array<int, 3>{static_cast<int>(c[0] * 255 + 0.5),
                                static_cast<int>(c[1] * 255 + 0.5),
                                static_cast<int>(c[2] * 255 + 0.5)};
    };
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) ++counts[key(x, y)];
    std::array<int, 3> background{};
    int most = 0;
    for (const auto& [colour, count] : counts)
      if (count > most) most = count, background = colour;
    Coverage out;
    out.width = image.width;
    out.height = image.height;
    std::size_t covered = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (key(x, y) != background) {
          ++covered;
          out.x0 = std::min(out.x0, x), out.x1 = std::max(out.x1, x);
          out.y0 = std::min(out.y0, y), out.y1 = std::max(out.y1, y);
        }
    out.fraction = static_cast<double>(covered) / static_cast<double>(image.pixel_count());
    return out;
  }

  fs::path folder_;
};

TEST_F(SweepReport, SheetColumnsAreTheChosenFramesAndTheReferenceIsARow) {
  // Every frame has its side picture (the frames section); the reference and the close-ups
  // only in the sheet's columns, 0, 30, ..., 150 degrees.
  const std::vector<std::size_t> columns = {0, 3, 6, 9, 12, 15};
  for (std::size_t f = 0; f < 16; ++f) {
    const bool column = std::find(columns.begin(), columns.end(), f) != columns.end();
    const std::string n = fmt::format("{:03d}", f);
    EXPECT_TRUE(fs::exists(images() / ("lbs/side_" + n + ".png"))) << f;
    EXPECT_EQ(fs::exists(images() / ("reference/side_" + n + ".png")), column) << f;
    EXPECT_EQ(fs::exists(images() / ("reference/closeup_" + n + ".png")), column) << f;
    EXPECT_EQ(fs::exists(images() / ("lbs/closeup_" + n + ".png")), column) << f;
    EXPECT_EQ(fs::exists(images() / ("lbs/heat_distance_side_" + n + ".png")), column) << f;
  }
  for (const char* sheet :
       {"contact_sheet_side.png", "contact_sheet_closeup.png",
        "contact_sheet_heat_distance_side.png", "contact_sheet_heat_strain_side.png"})
    EXPECT_TRUE(fs::exists(images() / sheet)) << sheet;
  // A 6-column sheet of two rows (lbs, reference) is far narrower than 16 columns would be.
  const render::Image sheet = render::read_image(images() / "contact_sheet_side.png");
  EXPECT_LT(sheet.width, 7 * 110 + 200);
  const std::string json = read_text(folder_ / "report/report.json");
  EXPECT_NE(json.find("contact_sheet_closeup.png"), std::string::npos);
}

TEST_F(SweepReport, TheSweepFillsTheFrameAndTheCloseUpIsTighter) {
  // Over the sweep, the limb reaches every border of the side view but the margin.
  Coverage all;
  for (const char* n : {"000", "003", "006", "009", "012", "015"}) {
    const Coverage c = coverage(images() / fmt::format("lbs/side_{}.png", n));
    all.x0 = std::min(all.x0, c.x0), all.x1 = std::max(all.x1, c.x1);
    all.y0 = std::min(all.y0, c.y0), all.y1 = std::max(all.y1, c.y1);
    all.width = c.width, all.height = c.height;
  }
  // (A square picture of this sweep leaves a third of its height empty.)
  EXPECT_GT(all.x1 - all.x0 + 1, 0.8 * all.width);
  EXPECT_GT(all.y1 - all.y0 + 1, 0.8 * all.height);
  // At 120 degrees the close-up of the elbow is mostly limb, the full view much less so.
  const Coverage full = coverage(images() / "lbs/side_012.png");
  const Coverage close = coverage(images() / "lbs/closeup_012.png");
  EXPECT_GT(close.fraction, 0.4);
  EXPECT_GT(close.fraction, 1.4 * full.fraction) << full.fraction;
  EXPECT_GT(coverage(images() / "reference/closeup_012.png").fraction, 0.4);
}

TEST_F(SweepReport, HeatMapsArePaintedWhereTheMethodDiffers) {
  // Distance to the reference: zero in the bind pose (the map's dark end everywhere), larger
  // round the elbow at 120 degrees (viridis' teals and greens there).
  auto bright = [&](const std::string& name) {
    const render::Image image = render::read_image(images() / name);
    std::size_t count = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const render::Rgb c = image.at(x, y);
        // Teal to yellow: not viridis' dark purple end, not the grey background.
        count += c[1] > 0.12f && c[1] > c[0] + 0.05f;
      }
    return count;
  };
  EXPECT_EQ(bright("lbs/heat_distance_side_000.png"), 0u);
  EXPECT_GT(bright("lbs/heat_distance_side_012.png"), 10u);
}

TEST_F(SweepReport, MetricPlotsShowTheReferenceDashedWhereItHasAValue) {
  const fs::path plots = folder_ / "report/plots";
  auto reference_curves = [&](const std::string& metric) {
    const std::string svg = read_text(plots / ("cylinder_bend_" + metric + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << metric;
    std::size_t count = 0;
    for (std::size_t at = svg.find(">reference<"); at != std::string::npos;
         at = svg.find(">reference<", at + 1))
      ++count;
    return count;
  };
  for (const char* metric :
       {"volume_ratio", "self_intersections", "joint_min_distance_ratio", "surface_distance_rms",
        "surface_distance_max", "rms_to_reference", "max_to_reference", "hausdorff_to_reference"})
    EXPECT_GT(reference_curves(metric), 0u) << metric;
  // The report holds no reference value of these: no curve is made up.
  for (const char* metric : {"frame_ms", "max_dihedral_deg", "edge_strain_max"})
    EXPECT_EQ(reference_curves(metric), 0u) << metric;
}

TEST(ImportedRig, GetsTheCloseUpOfItsMovingJointHeatMapsAndAViewer) {
  const fs::path folder = fresh_folder();
  CylinderParams params;
  params.rings = 16;
  params.segments = 12;
  params.bend_first_deg = 0.0;
  params.bend_last_deg = 90.0;
  params.bend_step_deg = 45.0;
  export_rig_scene(folder / "tube.gltf", make_cylinder_scene(params), Overwrite::kNo);
  const auto result = ccm_suite({"--quiet", "run", "--rig", (folder / "tube.gltf").string(),
                                 "--out", (folder / "report").string(), "--methods", "lbs"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Report report = read_report_folder(folder / "report");
  std::set<std::string> views;
  for (const ContactSheetRecord& sheet : report.contact_sheets) {
    EXPECT_TRUE(fs::exists(folder / "report" / sheet.path)) << sheet.path;
    views.insert(sheet.view);
  }
  for (const char* view : {"side", "closeup", "heat_distance side", "heat_strain side"})
    EXPECT_EQ(views.count(view), 1u) << view;
  ASSERT_EQ(report.viewers.size(), 1u);
  EXPECT_TRUE(fs::exists(folder / "report" / report.viewers.front().path));
}

}  // namespace
}  // namespace ccm::reports
