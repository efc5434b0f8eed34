// Reports opened in headless Chromium from file://: no JavaScript error, no failed or external
// request, every plot drawn (its series colours on the canvas), every video decodable, every
// image loaded, CSV downloads wired; full-page screenshots (screen and print) and a PDF are
// saved under <build>/tests/report/screenshots/ for a person to look at.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "browser.hpp"
#include "common/text.hpp"
#include "fixtures.hpp"
#include "render/run_render.hpp"
#include "report/format.hpp"
#include "report/report.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/tables.hpp"
#include "support/reference_table.hpp"
#include "support/test_cases.hpp"

namespace upanel {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kOut = UPANEL_REPORT_TEST_OUTPUT;
const std::string kSource = UPANEL_REPORT_TEST_SOURCE;

/// A drawn series leaves at least this many pixels of its colour on the canvas: a 1.5 px line
/// across a 300 px plot leaves ~450; axes and grid are grey and never match a series colour.
constexpr int kMinSeriesPixels = 60;
/// The 3-D view covers at least this fraction of its canvas with non-white pixels (the bodies
/// framed to fill most of the view cover ~20 %).
constexpr double kMinViewCoverage = 0.02;
/// A snapshot's bodies alone, without the wake, cover at least this fraction (the AR-6 wing at
/// its first step covers ~1.4 % of a 1100 px wide view framed for every snapshot).
constexpr double kMinBodyCoverage = 0.005;
/// HAVE_CURRENT_DATA: the browser decoded at least the first frame.
constexpr int kVideoDecoded = 2;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// A case built in code, with the name and description a case file would give it.
struct NamedCase {
  std::string name, description;
  solver::SimulationInput input;
};

/// Writes a run directory from `spec` the way `upanel run` does (snapshots, loads, sections, probes).
snapshot::RunSummary solve_into(const NamedCase& spec, const std::string& dir) {
  solver::Simulation sim(spec.input);
  snapshot::RunInfo info;
  info.case_name = spec.name;
  info.case_description = spec.description;
  info.case_file = "(built in report_browser_test)";
  info.case_yaml = "# case built in code: tests/support/test_cases.hpp\nname: " + spec.name + "\n";
  info.upanel_version = "test";
  info.started_utc = testing::kFixtureStarted;
  info.machine = "test machine";
  for (const solver::BodyInfo& b : sim.bodies()) {
    std::string comps;
    for (std::size_t c = 0; c < b.components.size(); ++c)
      comps += (c ? ", " : "") + b.components[c] + " (" + std::to_string(b.component_panels[c]) + ")";
    info.bodies.push_back({{"name", b.name},
                           {"panels", std::to_string(b.panels)},
                           {"trailing_edge_segments", std::to_string(b.trailing_edge_segments)},
                           {"components", comps},
                           {"reference_area", format_exact(b.reference.area)},
                           {"reference_chord", format_exact(b.reference.chord)},
                           {"reference_span", format_exact(b.reference.span)}});
  }
  snapshot::RunDirectoryWriter writer(dir, info, sim.load_names());
  struct ToDisk : solver::StepObserver {
    snapshot::RunDirectoryWriter& w;
    const solver::Simulation& sim;
    ToDisk(snapshot::RunDirectoryWriter& writer, const solver::Simulation& s) : w(writer), sim(s) {}
    void on_step(const solver::StepResult& r) override {
      w.write_step(r.snapshot, r.loads);
      snapshot::append_sections(w, r.sections);
      std::vector<std::string> names;
      for (const solver::ProbeSpec& p : sim.input().probes) names.push_back(p.name);
      snapshot::append_probes(w, r.snapshot.time, names, r.probes);
      snapshot::append_flight(w, r.flight);
    }
  } to_disk(writer, sim);
  const snapshot::RunSummary summary = sim.run({&to_disk});
  writer.finish(summary);
  return summary;
}

void render_into(const std::string& dir) {
  render::AnimationOptions a;
  a.style.width = 640;
  a.style.height = 360;
  a.video = true;
  a.fps = 12.0;
  (void)render::render_run(dir, a);
}

/// The exact Wagner function, the table cases/03_wagner ships, linear between rows.
double wagner(double s) {
  static const testing::ReferenceTable table(testing::wagner_csv(), "s", "phi");
  return table(s);
}

/// Writes validation.json for an impulsive start as the app will: checks and the Wagner curve.
void write_wagner_validation(const std::string& dir, double cl_inf) {
  const snapshot::RunDirectory run = snapshot::read_run_directory(dir);
  std::size_t cl = 0;
  for (std::size_t i = 0; i < run.loads.names.size(); ++i)
    if (run.loads.names[i] == "wing.CL") cl = i;
  double worst = 0.0;
  for (std::size_t i = 0; i < run.loads.time.size(); ++i) {
    const double s = 2.0 * run.loads.time[i];
    if (s >= 2.0) worst = std::max(worst, std::abs(run.loads.rows[i][cl] / cl_inf / wagner(s) - 1.0));
  }
  const double last_s = 2.0 * run.loads.time.back();
  Json v = {{"schema_version", 1},
            {"checks",
             {{{"name", "Wagner lift growth"},
               {"quantity", "max |CL/CL\u221e/\u03c6(s) \u2212 1|, s \u2265 2"},
               {"expected", 0.0},
               {"measured", worst},
               {"error", worst},
               {"error_kind", "relative"},
               // AR 6 settles faster than the 2-D function (cases/03_wagner/README.md).
               {"tolerance", 0.25},
               {"source", "Wagner (1925); exact values, Garrick NACA Report 629"}},
              {{"name", "Lift at the last step"},
               {"quantity", "wing.CL"},
               {"expected", cl_inf * wagner(last_s)},
               {"measured", run.loads.rows.back()[cl]},
               {"error_kind", "relative"},
               {"tolerance", 0.12}}}},
            {"curves",
             {{{"name", "Lift growth after the impulsive start"},
               {"x_label", "s = 2 U t / c [half-chords]"},
               {"y_label", "CL(t) / CL(\u221e) [\u2013]"},
               {"reference_label", "Wagner \u03c6(s), exact (2-D)"},
               {"measured_label", "upanel, AR 6"},
               {"source", "Garrick, NACA Report 629 (1938)"},
               {"csv", "wagner.csv"},
               {"x_column", "s"},
               {"y_column", "phi"},
               {"against", "wing.CL"},
               {"x_scale", 2.0},
               {"y_scale", 1.0 / cl_inf}}}}};
  // A validation names tables inside its run directory, as upanel's own copies them.
  fs::copy_file(testing::wagner_csv(), fs::path(dir) / "wagner.csv", fs::copy_options::overwrite_existing);
  std::ofstream(fs::path(dir) / "validation.json") << v.dump(2);
}

NamedCase wagner_spec(double dt, int steps) {
  NamedCase c{"wagner_dt" + std::string(dt < 0.2 ? "0125" : "025"),
              "Impulsively started rectangular NACA 0012 wing, AR 6, alpha 5 deg, U dt / c = " + format_exact(dt),
              testing::wagner_case(6.0, "0012", 8, 10, 5.0, dt, steps)};
  c.input.probes.push_back({"root_upper", "wing", Eigen::Vector3d(0.1, 0.2, 0.05)});
  c.input.probes.push_back({"tip_lower", "wing", Eigen::Vector3d(0.3, 2.8, -0.04)});
  return c;
}

/// A directory of its own for the running test: ctest runs each test in its own process,
/// possibly in parallel, so tests share no run directories.
std::string test_root() {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string root = kOut + "/browser_runs/" + t->name();
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

/// The steady wing (rendered: one frame); returns its CL, the CL(inf) of the impulsive starts.
double make_steady(const std::string& dir) {
  const NamedCase steady{"wing_steady", "Rectangular NACA 0012 wing, AR 6, alpha 5 deg (steady)",
                         testing::wing_case(6.0, 1.0, false, "0012", 5.0, 8, 10, geometry::Spacing::Cosine)};
  solve_into(steady, dir);
  render_into(dir);
  const snapshot::RunDirectory s = snapshot::read_run_directory(dir);
  for (std::size_t i = 0; i < s.loads.names.size(); ++i)
    if (s.loads.names[i] == "wing.CL") return s.loads.rows.back()[i];
  ADD_FAILURE() << "no wing.CL in " << dir;
  return 1.0;
}

/// An impulsive start rendered with video, with sections, probes and validation.json.
void make_wagner(const std::string& dir, double dt, int steps, double cl_inf) {
  solve_into(wagner_spec(dt, steps), dir);
  render_into(dir);
  write_wagner_validation(dir, cl_inf);
}

struct Expect {
  bool plots = true;  ///< the page has interactive plots
  int videos = 0;
  bool view3d = true;
};

void expect_renders_in_browser(const std::string& html, const std::string& name, const Expect& expect) {
  ASSERT_TRUE(fs::exists(UPANEL_CHROMIUM)) << UPANEL_CHROMIUM << " not found: install the Debian package chromium "
                                           << "(README set-up), or set -DUPANEL_CHROMIUM=PATH";
  testing::BrowserOptions o;
  o.chromium = UPANEL_CHROMIUM;
  o.work_dir = kOut + "/browser_profiles/" + name;
  fs::create_directories(o.work_dir);
  o.screenshot = kOut + "/screenshots/" + name + ".png";
  o.print_screenshot = kOut + "/screenshots/" + name + "_print.png";
  o.pdf = kOut + "/screenshots/" + name + ".pdf";
  const std::string url = "file://" + fs::absolute(html).lexically_normal().string();
  const testing::BrowserResult r =
      testing::open_in_chromium(url, read_text(kSource + "/probe_init.js"), read_text(kSource + "/probe_check.js"), o);
  for (const std::string& e : r.errors) ADD_FAILURE() << name << ": " << e;
  const Json& p = r.probe;
  ASSERT_TRUE(p.is_object()) << "no probe result\n" << r.log;
  for (const Json& e : p["errors"]) ADD_FAILURE() << name << ": " << e.get<std::string>();
  for (const Json& e : p["external"]) ADD_FAILURE() << name << ": external reference " << e.get<std::string>();

  const std::string text = read_text(html);
  const std::size_t plot_elements = count_of(text, "class=\"plot-area\"");
  EXPECT_EQ(p["plots"].size(), plot_elements);
  if (expect.plots) {
    EXPECT_GT(plot_elements, 0u) << name << ": expected interactive plots";
  }
  EXPECT_EQ(p["leftovers"].get<int>(), 0) << name << ": plots left showing their no-JavaScript placeholder";
  for (const Json& plot : p["plots"]) {
    EXPECT_GE(plot["canvases"].get<int>(), 1) << name << ": " << plot.dump();
    EXPECT_GE(plot["series_pixels"].get<int>(), kMinSeriesPixels)
        << name << ": plot " << plot["id"] << " shows too little of its series' colours: " << plot.dump();
  }
  EXPECT_EQ(static_cast<int>(p["videos"].size()), expect.videos) << name;
  for (const Json& v : p["videos"]) {
    EXPECT_GE(v["ready_state"].get<int>(), kVideoDecoded) << name << ": video not decoded: " << v.dump();
    EXPECT_GT(v["width"].get<int>(), 0) << name << ": " << v.dump();
    EXPECT_EQ(v["error"].get<int>(), 0) << name << ": " << v.dump();
  }
  for (const Json& i : p["images"]) EXPECT_TRUE(i["ok"].get<bool>()) << name << ": image not decoded: " << i.dump();
  for (const Json& d : p["downloads"])
    EXPECT_EQ(d["href"].get<std::string>(), "blob:") << name << ": CSV link not wired: " << d.dump();
  EXPECT_EQ(p["views"].size(), expect.view3d ? 1u : 0u) << name;
  for (const Json& v : p["views"]) {
    EXPECT_TRUE(v["canvas"].get<bool>()) << name << ": no WebGL canvas";
    EXPECT_GE(v["coloured_fraction"].get<double>(), kMinViewCoverage) << name << ": 3-D view empty: " << v.dump();
  }
  for (const std::string& f : {o.screenshot, o.print_screenshot, o.pdf}) {
    EXPECT_TRUE(fs::exists(f) && fs::file_size(f) > 1000) << f;
  }
  std::printf(
      "%s: %zu plots, %zu videos, %zu images, page height %d px\n  screenshot %s\n  print      %s\n  pdf        %s\n",
      name.c_str(), p["plots"].size(), p["videos"].size(), p["images"].size(), p.value("height", 0),
      o.screenshot.c_str(), o.print_screenshot.c_str(), o.pdf.c_str());
}

report::ReportOptions options() {
  report::ReportOptions o;
  o.generator = "upanel report_browser_test";
  return o;
}

TEST(ReportBrowser, UnsteadyRunWithVideoValidationAnd3DView) {
  const std::string root = test_root();
  make_wagner(root + "/wagner_dt025", 0.25, 24, make_steady(root + "/wing_steady"));
  const report::ReportResult r = report::write_report({root + "/wagner_dt025"}, "", options());
  for (const std::string& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  expect_renders_in_browser(r.file, "unsteady", {true, 1, true});
}

TEST(ReportBrowser, SteadyRunShowsTablesAndItsFrame) {
  const std::string root = test_root();
  make_steady(root + "/wing_steady");
  const report::ReportResult r = report::write_report({root + "/wing_steady"}, "", options());
  for (const std::string& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  expect_renders_in_browser(r.file, "steady", {true, 0, true});
}

TEST(ReportBrowser, ComparisonOverlaysTwoTimeSteps) {
  const std::string root = test_root();
  const double cl_inf = make_steady(root + "/wing_steady");
  make_wagner(root + "/wagner_dt025", 0.25, 24, cl_inf);
  make_wagner(root + "/wagner_dt0125", 0.125, 48, cl_inf);
  const report::ReportResult r =
      report::write_report({root + "/wagner_dt025", root + "/wagner_dt0125"}, root + "/comparison.html", options());
  for (const std::string& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  expect_renders_in_browser(r.file, "comparison", {true, 2, false});
}

TEST(ReportBrowser, LargeVideoIsLinkedAndStillPlays) {
  const std::string root = test_root();
  make_wagner(root + "/wagner_dt025", 0.25, 24, make_steady(root + "/wing_steady"));
  report::ReportOptions o = options();
  o.max_inline_video_bytes = 0;
  const report::ReportResult r =
      report::write_report({root + "/wagner_dt025"}, root + "/wagner_dt025/report_linked.html", o);
  const std::string text = read_text(r.file);
  EXPECT_NE(text.find("src=\"animation.mp4\""), std::string::npos);
  expect_renders_in_browser(r.file, "linked_video", {true, 1, true});
}

TEST(ReportBrowser, TwoViewsGiveTwoVideosWithHeadingsAndStrips) {
  const std::string root = test_root();
  const std::string dir = root + "/wagner_views";
  solve_into(wagner_spec(0.25, 12), dir);
  std::vector<render::RenderView> views(2);
  for (render::RenderView& v : views) {
    v.options.style.width = 480;
    v.options.style.height = 270;
    v.options.video = true;
    v.options.fps = 12.0;
  }
  views[0].name = "top";
  views[0].options.camera.preset = render::CameraPreset::Top;
  views[1].name = "iso";
  const std::vector<render::ViewResult> rendered = render::render_run_views(dir, views);
  for (const render::ViewResult& v : rendered) EXPECT_EQ(v.result.video_codec, "h264") << v.name;
  const report::ReportResult r = report::write_report({dir}, "", options());
  for (const std::string& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  const std::string text = read_text(r.file);
  EXPECT_EQ(count_of(text, "<video "), 2u);
  EXPECT_NE(text.find(">Top view</h3>"), std::string::npos);
  EXPECT_NE(text.find(">Iso view</h3>"), std::string::npos);
  EXPECT_LT(text.find(">Top view</h3>"), text.find(">Iso view</h3>")) << "views in the order rendered";
  EXPECT_EQ(count_of(text, "<div class=\"strip\">"), 2u) << "a frame strip per view";
  EXPECT_NE(text.find("Animation (top view), 12 frames"), std::string::npos);
  EXPECT_NE(text.find("Animation (iso view), 12 frames"), std::string::npos);
  expect_renders_in_browser(r.file, "two_views", {true, 2, true});
}

TEST(ReportBrowser, SyntheticTwoBodiesWithComponentsAndFailingCheck) {
  const std::string root = test_root();
  testing::write_unsteady_fixture(root + "/flyby", testing::SyntheticRunOptions{});
  const report::ReportResult r = report::write_report({root + "/flyby"}, "", options());
  for (const std::string& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  expect_renders_in_browser(r.file, "synthetic", {true, 0, true});
}

TEST(ReportBrowser, FreeFlightPlotsDrawEveryFreeBodysMotion) {
  // A free wing with six degrees of freedom and gravity (the resume test's case): its Flight
  // section's plots draw in the browser like every other plot.
  const std::string root = test_root();
  const case_file::CaseFile c =
      case_file::load_case(std::string(UPANEL_SOURCE_DIR) + "/tests/data/cases/resume_free.yaml");
  solve_into({c.name, c.description, c.input}, root + "/free");
  const report::ReportResult r = report::write_report({root + "/free"}, "", options());
  for (const std::string& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  const std::string html = read_text(r.file);
  const std::size_t at = html.find("<section id=\"flight\">");
  ASSERT_NE(at, std::string::npos);
  const std::string section = html.substr(at, html.find("</section>", at) - at);
  // Attitude (3), altitude and lateral deviation, rates (3) and load factor: all free.
  EXPECT_EQ(count_of(section, "class=\"plot-area\""), 9u);
  expect_renders_in_browser(r.file, "free_flight", {true, 0, true});
}

/// Two boxes {l, t, r, b} [CSS px] overlap by more than this in both directions (anti-aliased
/// glyph edges may touch).
constexpr double kOverlapTolerancePx = 0.5;
/// A tick label's box is one line of 11 px text; a wrapped label ("5.0000000" over "9") is two.
constexpr double kMaxTickHeightPx = 18.0;
/// Longest tick label (as ReportFormat.TickLabelsShortInOneNotationPerAxis): "-2.5e-9".
constexpr std::size_t kMaxTickChars = 7;
/// The page's widths a report must read well at: a laptop and a narrow window (one plot per row).
constexpr int kWideWindow = 1400;
constexpr int kNarrowWindow = 800;

bool overlap(const Json& a, const Json& b) {
  const double w =
      std::min(a["r"].get<double>(), b["r"].get<double>()) - std::max(a["l"].get<double>(), b["l"].get<double>());
  const double h =
      std::min(a["b"].get<double>(), b["b"].get<double>()) - std::max(a["t"].get<double>(), b["t"].get<double>());
  return w > kOverlapTolerancePx && h > kOverlapTolerancePx;
}

/// Tick sets the page's tick rule (report.js) must label as report/format.cpp does.
std::vector<std::vector<double>> tick_table() {
  std::vector<std::vector<double>> table{{-5e-9, 0.0, 5e-9},
                                         {0.0, 1e-6, 2e-6, 3e-6, 4e-6},
                                         {0.0, 0.05, 0.1, 0.15},
                                         {0.1 + 0.2, 0.4, 0.5},
                                         {-0.0015, -0.001, -0.0005, 0.0},
                                         {0.00123, 0.00124},
                                         {2e6, 4e6, 6e6},
                                         {1.2e7, 1.4e7},
                                         {-1e-8, -5e-9, 1e-25, 5e-9}};
  for (const double scale : {7e-9, 4e-6, 2e-3, 0.15, 6.5, 1.1e4})
    for (const double step : {1.0, 2.0, 5.0}) {
      const double unit = step * std::pow(10.0, std::floor(std::log10(scale)) - 1.0);
      std::vector<double> ticks;
      for (int i = -4; i <= 7; ++i) ticks.push_back(i * unit);
      table.push_back(ticks);
    }
  return table;
}

TEST(ReportBrowser, PlotsReadableAtTwoWidthsAnd3DViewSteps) {
  // An impulsive start (a lift spike at step 1; CY zero to round-off) written every step: 24
  // snapshots, of which the view embeds 10.
  const std::string root = test_root();
  const std::string dir = root + "/wagner";
  solve_into(wagner_spec(0.25, 24), dir);
  report::ReportOptions ro = options();
  ro.view3d.max_snapshots = 10;
  const report::ReportResult r = report::write_report({dir}, "", ro);
  for (const std::string& w : r.warnings) ADD_FAILURE() << "warning: " << w;
  ASSERT_TRUE(fs::exists(UPANEL_CHROMIUM)) << UPANEL_CHROMIUM << " not found: install the Debian package chromium";
  const std::vector<std::vector<double>> table = tick_table();
  const std::string probe =
      "window.__upanelTickTable = " + Json(table).dump() + ";\n" + read_text(kSource + "/probe_plots.js");
  for (const int width : {kWideWindow, kNarrowWindow}) {
    SCOPED_TRACE("window " + std::to_string(width) + " px wide");
    testing::BrowserOptions o;
    o.chromium = UPANEL_CHROMIUM;
    o.width = width;
    o.work_dir = kOut + "/browser_profiles/plots_" + std::to_string(width);
    fs::create_directories(o.work_dir);
    o.screenshot = kOut + "/screenshots/plots_" + std::to_string(width) + ".png";
    const testing::BrowserResult b = testing::open_in_chromium(
        "file://" + fs::absolute(r.file).lexically_normal().string(), read_text(kSource + "/probe_init.js"), probe, o);
    for (const std::string& e : b.errors) ADD_FAILURE() << e;
    const Json& p = b.probe;
    ASSERT_TRUE(p.is_object()) << "no probe result\n" << b.log;
    for (const Json& e : p["errors"]) ADD_FAILURE() << e.get<std::string>();
    EXPECT_EQ(p["width"].get<int>(), width);

    // Titles never over tick labels; tick labels short and on one line.
    int toggles = 0, zero_labels = 0;
    ASSERT_GE(p["plots"].size(), 9u);
    for (const Json& plot : p["plots"]) {
      const std::string name = plot["title"].get<std::string>();
      ASSERT_FALSE(plot["y_ticks"].empty()) << name;
      for (const char* axis : {"y", "x"}) {
        const Json& title = plot[std::string(axis) + "_title"];
        ASSERT_TRUE(title.is_object()) << name << ": no " << axis << " title";
        for (const Json& tick : plot[std::string(axis) + "_ticks"]) {
          const std::string text = tick["text"].get<std::string>();
          EXPECT_FALSE(overlap(title, tick["box"])) << name << ": the " << axis << " title " << title.dump()
                                                    << " overlaps tick '" << text << "' " << tick["box"].dump();
          EXPECT_LE(text.size(), kMaxTickChars) << name << ": tick '" << text << "'";
          EXPECT_LE(tick["box"]["b"].get<double>() - tick["box"]["t"].get<double>(), kMaxTickHeightPx)
              << name << ": tick '" << text << "' wraps";
        }
      }
      // Round-off: drawn as zero and said so; the Wagner wing's side force is one.
      const std::string legend = plot["legend"].get<std::string>();
      if (name.rfind("CY ", 0) == 0) {
        EXPECT_NE(legend.find("0 (|CY| < 1e-8)"), std::string::npos) << name << ": " << legend;
        EXPECT_EQ(plot["data_range"][0].get<double>(), 0.0) << "drawn as zero";
        EXPECT_EQ(plot["data_range"][1].get<double>(), 0.0) << "drawn as zero";
      }
      zero_labels += legend.find(" < 1e-8)") != std::string::npos ? 1 : 0;
      // The start transient: out of the default range, one click brings it back, another hides it.
      if (!plot.contains("toggle")) continue;
      ++toggles;
      const Json& t = plot["toggle"];
      EXPECT_TRUE(t["shown"].get<bool>()) << name << ": toggle hidden";
      EXPECT_EQ(t["text"], "Show the start");
      EXPECT_EQ(t["pressed_text"], "Hide the start");
      const double data_lo = plot["data_range"][0].get<double>(), data_hi = plot["data_range"][1].get<double>();
      const auto covers = [&](const Json& range) {
        return range[0].get<double>() <= data_lo && range[1].get<double>() >= data_hi;
      };
      EXPECT_FALSE(covers(plot["y_range"])) << name << ": the default range " << plot["y_range"].dump()
                                            << " shows the spike of " << plot["data_range"].dump();
      EXPECT_TRUE(covers(t["full_range"])) << name << ": 'Show the start' gives " << t["full_range"].dump();
      EXPECT_TRUE(covers(t["after_dblclick"]["y"])) << name << ": a double-click keeps the full range";
      EXPECT_EQ(t["after_dblclick"]["x"], plot["x_range"]) << name << ": a double-click restores the whole run";
      EXPECT_EQ(t["restored_range"], plot["y_range"]) << name << ": 'Hide the start' restores the default";
    }
    EXPECT_GE(toggles, 3) << "CL, CFz and the validation curve start with a spike at least";
    EXPECT_GE(zero_labels, 2) << "CY and CFy are zero to round-off";

    // The page labels ticks as report/format.cpp does.
    ASSERT_EQ(p["ticks"].size(), table.size());
    for (std::size_t i = 0; i < table.size(); ++i)
      EXPECT_EQ(p["ticks"][i].get<std::vector<std::string>>(), report::format_ticks(table[i])) << Json(table[i]).dump();

    // The 3-D view steps through 10 of the 24 snapshots, from the last.
    const Json& v = p["view"];
    ASSERT_TRUE(v.is_object()) << "no 3-D view stepping";
    EXPECT_EQ(v["count"], 10);
    EXPECT_EQ(v["slider_max"], "9");
    EXPECT_EQ(v["steps_note"].get<std::string>().rfind("10 of the run's 24 snapshots", 0), 0u) << v["steps_note"];
    EXPECT_EQ(v["last"]["index"], 9);
    EXPECT_EQ(v["last"]["time"], "t = 6 s (step 24)");
    EXPECT_EQ(v["first"]["index"], 0);
    EXPECT_EQ(v["first"]["time"], "t = 0.25 s (step 1)");
    EXPECT_EQ(v["first"]["caption"].get<std::string>().rfind("t = 0.25 s (step 1): ", 0), 0u) << v["first"]["caption"];
    EXPECT_NE(v["first"]["hash"], v["last"]["hash"]) << "the first snapshot looks the same as the last";
    EXPECT_GE(v["first"]["coloured"].get<double>(), kMinBodyCoverage);
    EXPECT_EQ(v["next"]["index"], 1);
    EXPECT_NE(v["next"]["time"], v["first"]["time"]);
    EXPECT_EQ(v["back"]["time"], v["last"]["time"]);
    EXPECT_EQ(v["back"]["hash"], v["last"]["hash"]) << "back at the last snapshot, the same picture";
    std::printf(
        "window %d px: %zu plots, %d with a start toggle, %d round-off labels; 3-D view %d snapshots\n  screenshot "
        "%s\n",
        width, p["plots"].size(), toggles, zero_labels, v["count"].get<int>(), o.screenshot.c_str());
  }
}

TEST(ReportBrowser, UserStringsStayTextInPlots) {
  // Validation labels, curve names and the case name are the user's strings: markup in them
  // must show as text, never run (an image whose error handler sets the title, a closing
  // script tag in the page's data).
  const std::string root = test_root() + "/hostile";
  testing::write_unsteady_fixture(root, testing::SyntheticRunOptions{});
  const std::string payload = "<img src=x onerror=\"document.title='XSS'\">";
  Json v = Json::parse(read_text(root + "/validation.json"));
  for (Json& c : v["curves"]) {
    c["x_label"] = "s " + payload;
    c["y_label"] = "CL " + payload;
    c["name"] = "</script><script>document.title='XSS2'</script>";
    c["reference_label"] = payload;
  }
  std::ofstream(root + "/validation.json") << v.dump(2);
  const report::ReportResult r = report::write_report({root}, "", options());
  expect_renders_in_browser(r.file, "hostile_labels", {true, 0, true});
  testing::BrowserOptions o;
  o.chromium = UPANEL_CHROMIUM;
  o.work_dir = kOut + "/browser_profiles/hostile_title";
  fs::create_directories(o.work_dir);
  const testing::BrowserResult b =
      testing::open_in_chromium("file://" + fs::absolute(r.file).lexically_normal().string(),
                                read_text(kSource + "/probe_init.js"), read_text(kSource + "/probe_check.js"), o);
  ASSERT_TRUE(b.probe.is_object()) << b.log;
  const std::string title = b.probe.value("title", "");
  std::printf("title after load: '%s'\n", title.c_str());
  EXPECT_EQ(title.find("XSS"), std::string::npos) << "a label ran as script: " << title;
}

TEST(ReportBrowser, ContentSecurityPolicyStopsMarkupThatEscapingMissed) {
  // Defence in depth: were a user string ever to reach the page unescaped, the page's policy
  // still runs none of it. The payloads are put into a real report's body by hand, as an
  // escaping bug would; upanel's own scripts must still run (plots drawn, no violation of theirs).
  const std::string root = test_root() + "/csp";
  testing::write_unsteady_fixture(root, testing::SyntheticRunOptions{});
  const report::ReportResult r = report::write_report({root}, "", options());
  std::string html = read_text(r.file);
  const std::size_t body = html.find("<body");
  ASSERT_NE(body, std::string::npos);
  const std::size_t open_end = html.find('>', body) + 1;
  html.insert(open_end,
              "<img src=x onerror=\"document.title='CSP1'\">"
              "<script>document.title='CSP2'</script>"
              "<a id=csp3 href=\"javascript:document.title='CSP3'\">x</a>");
  const std::string page = root + "/injected.html";
  std::ofstream(page, std::ios::binary) << html;
  testing::BrowserOptions o;
  o.chromium = UPANEL_CHROMIUM;
  o.work_dir = kOut + "/browser_profiles/csp";
  fs::create_directories(o.work_dir);
  const testing::BrowserResult b =
      testing::open_in_chromium("file://" + fs::absolute(page).lexically_normal().string(),
                                read_text(kSource + "/probe_init.js"), read_text(kSource + "/probe_check.js"), o);
  ASSERT_TRUE(b.probe.is_object()) << b.log;
  const std::string title = b.probe.value("title", "");
  std::string violations;
  for (const std::string& e : b.errors)
    if (e.find("Content Security Policy") != std::string::npos) violations += e.substr(0, 160) + "\n";
  std::printf("title after load: '%s'; policy violations reported:\n%s", title.c_str(), violations.c_str());
  EXPECT_EQ(title.find("CSP"), std::string::npos) << "injected markup ran: " << title;
  EXPECT_NE(violations.find("inline"), std::string::npos) << "the browser reported no blocked inline script";
  EXPECT_GE(b.probe["plots"].size(), 1u) << "upanel's own scripts did not run under the policy";
  for (const Json& plot : b.probe["plots"]) EXPECT_GE(plot["canvases"].get<int>(), 1) << plot.dump();
}

TEST(ReportBrowser, HarnessReportsErrorsBrokenResourcesAndExternalRequests) {
  // Negative control: the checks above are only worth something if they can fail.
  ASSERT_TRUE(fs::exists(UPANEL_CHROMIUM)) << UPANEL_CHROMIUM << " not found: install the Debian package chromium";
  const std::string page = test_root() + "/broken.html";
  std::ofstream(page)
      << "<!DOCTYPE html><html><body><img src=\"data:image/png;base64,AAAA\">"
         "<img src=\"http://127.0.0.1:9/outside.png\">"
         "<script>console.error('boom');</script><script>window.noSuchFunction();</script></body></html>";
  testing::BrowserOptions o;
  o.chromium = UPANEL_CHROMIUM;
  o.work_dir = kOut + "/browser_profiles/broken";
  fs::create_directories(o.work_dir);
  const testing::BrowserResult r = testing::open_in_chromium("file://" + page, read_text(kSource + "/probe_init.js"),
                                                             read_text(kSource + "/probe_check.js"), o);
  std::string all;
  for (const std::string& e : r.errors) all += e + "\n";
  for (const nlohmann::json& e : r.probe["errors"]) all += e.get<std::string>() + "\n";
  for (const nlohmann::json& e : r.probe["external"]) all += "external " + e.get<std::string>() + "\n";
  EXPECT_NE(all.find("JavaScript exception"), std::string::npos) << all;
  EXPECT_NE(all.find("console.error: boom"), std::string::npos) << all;
  EXPECT_NE(all.find("resource failed: <img> data:image/png"), std::string::npos) << all;
  EXPECT_NE(all.find("external request: http://127.0.0.1:9/outside.png"), std::string::npos) << all;
  EXPECT_NE(all.find("external img: http://127.0.0.1:9/outside.png"), std::string::npos) << all;
}

}  // namespace
}  // namespace upanel
