// Unit tests of the report module: formatting, encoding, CSV and validation.json reading,
// labels, templates (errors, escaping, self-containedness), the 3-D view data, write_report.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/base64.hpp"
#include "fixtures.hpp"
#include "png.hpp"
#include "report/build_view.hpp"
#include "report/encode.hpp"
#include "report/errors.hpp"
#include "report/format.hpp"
#include "report/html.hpp"
#include "report/plot_range.hpp"
#include "report/report.hpp"
#include "report/run_data.hpp"
#include "report/spectrum.hpp"
#include "report/view3d.hpp"
#include "solver/snapshot/run_dir.hpp"

namespace upanel::report {
namespace {
namespace fs = std::filesystem;

const std::string kOut = UPANEL_REPORT_TEST_OUTPUT;
/// Values read back from text written with format_number are exact.
constexpr double kExact = 0.0;
/// Relative error computed by the reader: (measured - expected) / |expected| in double.
constexpr double kComputedErrorTolerance = 1e-15;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

void write_text(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

/// The page's plot and download data (its upanel-data script), null when it has none.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "id=\"upanel-data\">";
  const std::size_t at = html.find(open);
  if (at == std::string::npos) return nullptr;
  return nlohmann::json::parse(html.substr(at + open.size(), html.find("</script>", at) - at - open.size()));
}

/// A fresh directory under the build tree for one test.
std::string scratch(const std::string& name) {
  const std::string d = kOut + "/unit/" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// "flyby" (8 steps, frames, validation) or "steady", written for the running test only
/// (ctest runs each test in its own process, maybe in parallel).
std::string fixture(const std::string& name) {
  const std::string dir =
      kOut + "/unit_runs/" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "/" + name;
  static std::set<std::string> written;  // by this process: rewritten once, then reused
  if (!written.insert(dir).second) return dir;
  fs::remove_all(dir);
  if (name == "steady") {
    testing::write_steady_fixture(dir);
  } else {
    testing::SyntheticRunOptions o;
    o.steps = 8;
    o.snapshot_every = 4;
    testing::write_unsteady_fixture(dir, o);
  }
  return dir;
}

ReportOptions pinned() {
  ReportOptions o;
  o.generated_utc = "2026-02-03T04:05:06Z";
  o.generator = "upanel unit-test";
  return o;
}

// --- formatting -------------------------------------------------------------------------------

TEST(ReportFormat, FixedDecimalsNeverShowNegativeZero) {
  EXPECT_EQ(format_fixed(0.39632733388455704, 5), "0.39633");
  EXPECT_EQ(format_fixed(-5.6e-15, 5), "0.00000");
  EXPECT_EQ(format_fixed(-0.002081, 5), "-0.00208");
  EXPECT_EQ(format_fixed(std::numeric_limits<double>::quiet_NaN(), 3), "NaN");
  EXPECT_EQ(format_fixed(-std::numeric_limits<double>::infinity(), 3), "\u2212\u221e");
}

TEST(ReportFormat, SignificantDigitsSwitchToScientificOutsideReadableRange) {
  EXPECT_EQ(format_significant(0.008438215597516074, 4), "0.008438");
  EXPECT_EQ(format_significant(1488, 4), "1488");
  EXPECT_EQ(format_significant(2.5, 4), "2.5");
  EXPECT_EQ(format_significant(9.99996, 4), "10");
  EXPECT_EQ(format_significant(7.73e-17, 3), "7.73e-17");
  EXPECT_EQ(format_significant(1.2e7, 3), "1.2e+7");
  EXPECT_EQ(format_significant(0.0, 3), "0");
}

TEST(ReportFormat, DurationsBytesPercentages) {
  EXPECT_EQ(format_duration(0.00053), "0.53 ms");
  EXPECT_EQ(format_duration(0.042), "42 ms");
  EXPECT_EQ(format_duration(1.077976), "1.08 s");
  EXPECT_EQ(format_duration(125.2), "2 min 05 s");
  EXPECT_EQ(format_duration(3725.0), "1 h 02 min");
  EXPECT_EQ(format_bytes(812), "812 B");
  EXPECT_EQ(format_bytes(38532), "38.5 kB");
  EXPECT_EQ(format_bytes(3'226'256), "3.23 MB");
  EXPECT_EQ(format_percent(0.0271, 2), "2.71\u202f%");
  EXPECT_EQ(format_css_percent(1.7), "100.0%");
}

/// Longest tick label a plot axis gets from ticks as dygraphs chooses them (1, 2, 5 times a
/// power of ten apart) over any range: "-0.0015", "-2.5e-9", "1.2e+7".
constexpr std::size_t kMaxTickChars = 7;

TEST(ReportFormat, TickLabelsShortInOneNotationPerAxis) {
  using V = std::vector<std::string>;
  // The Wagner report's CY axis (|CY| ~ 7e-9) was labelled "5.0000000" over "9".
  EXPECT_EQ(format_ticks({-5e-9, 0.0, 5e-9}), (V{"-5e-9", "0", "5e-9"}));
  EXPECT_EQ(format_ticks({-5e-9, -2.5e-9, 0.0, 2.5e-9, 5e-9}), (V{"-5e-9", "-2.5e-9", "0", "2.5e-9", "5e-9"}));
  // Croll: "0.000002" beside its title; now 2e-6.
  EXPECT_EQ(format_ticks({0.0, 1e-6, 2e-6, 3e-6, 4e-6}), (V{"0", "1e-6", "2e-6", "3e-6", "4e-6"}));
  EXPECT_EQ(format_ticks({2e-8, 4e-8, 6e-8, 8e-8, 1e-7}), (V{"2e-8", "4e-8", "6e-8", "8e-8", "1e-7"}));
  // Plain within [1e-3, 1e6), with the decimals the step needs and no trailing zeros.
  EXPECT_EQ(format_ticks({0.0, 0.05, 0.1, 0.15, 0.2}), (V{"0", "0.05", "0.1", "0.15", "0.2"}));
  EXPECT_EQ(format_ticks({0.1 + 0.2, 0.4, 0.5}), (V{"0.3", "0.4", "0.5"})) << "sums of steps are not exact";
  EXPECT_EQ(format_ticks({-0.0015, -0.001, -0.0005, 0.0}), (V{"-0.0015", "-0.001", "-0.0005", "0"}));
  EXPECT_EQ(format_ticks({0.00123, 0.00124}), (V{"0.00123", "0.00124"})) << "a zoomed axis keeps its digits";
  EXPECT_EQ(format_ticks({10000.0, 20000.0, 30000.0}), (V{"10000", "20000", "30000"}));
  EXPECT_EQ(format_ticks({2e6, 4e6, 6e6}), (V{"2e+6", "4e+6", "6e+6"}));
  EXPECT_EQ(format_ticks({1.2e7, 1.4e7}), (V{"1.2e+7", "1.4e+7"}));
  // One notation per axis: 0.0005 written like its neighbour 0.001, not as 5e-4.
  EXPECT_EQ(format_ticks({0.0005, 0.001}), (V{"0.0005", "0.001"}));
  // Zero from tick arithmetic (-5e-9 + 5e-9 in steps) is "0", never "-0" or "1e-25".
  EXPECT_EQ(format_ticks({-1e-8, -5e-9, -5e-9 + 5e-9 + 1e-25, 5e-9}), (V{"-1e-8", "-5e-9", "0", "5e-9"}));
  EXPECT_EQ(format_ticks({-0.1, -0.0, 0.1}), (V{"-0.1", "0", "0.1"}));
  EXPECT_EQ(format_ticks({0.0, 0.0}), (V{"0", "0"}));
  EXPECT_EQ(format_ticks({}), V{});
  // Every axis dygraphs can choose for a series that is not zero to round-off (plot_range.hpp:
  // those are drawn on a fixed axis) is short; smaller ones add an exponent digit ("-2.5e-12").
  for (const double scale : {kRoundOffCoefficient, 4e-6, 2e-3, 0.15, 0.9, 6.5, 48.0, 1.1e4, 3e7})
    for (const double step : {1.0, 2.0, 5.0}) {
      const double unit = step * std::pow(10.0, std::floor(std::log10(scale)) - 1.0);
      std::vector<double> ticks;
      for (int i = -6; i <= 6; ++i) ticks.push_back(i * unit);
      for (const std::string& t : format_ticks(ticks))
        EXPECT_LE(t.size(), kMaxTickChars) << "'" << t << "' at scale " << scale << ", step " << unit;
    }
}

// --- plot ranges ------------------------------------------------------------------------------

TEST(ReportPlotRange, RoundOffSeriesAreZeroAndSaySo) {
  // cases/03_wagner: CY and CFy reach 6.6e-9, Cn 8.8e-8, Croll 3.7e-6 against CL 0.89.
  const double threshold = roundoff_threshold(0.89);
  EXPECT_EQ(threshold, kRoundOffCoefficient);
  EXPECT_TRUE(is_roundoff({2.2e-18, -5.6e-13, 6.58e-9, -3e-9}, threshold));
  EXPECT_FALSE(is_roundoff({0.0, 8.8e-8}, threshold)) << "Cn of the Wagner case is a (small) value";
  EXPECT_FALSE(is_roundoff({}, threshold)) << "no data is no statement";
  EXPECT_TRUE(is_roundoff({kNan, 1e-12}, threshold)) << "gaps are ignored";
  EXPECT_FALSE(is_roundoff({1e-12, std::numeric_limits<double>::infinity()}, threshold));
  EXPECT_EQ(roundoff_text("CY", threshold), "0 (|CY| < 1e-8)");
  // A body with large coefficients: the relative bound takes over.
  EXPECT_DOUBLE_EQ(roundoff_threshold(5.0), kRoundOffCoefficient);
  EXPECT_DOUBLE_EQ(roundoff_threshold(5e2 * 1e2), 5e4 * kRoundOffRelative);
  EXPECT_EQ(roundoff_text("CT", roundoff_threshold(5e4)), "0 (|CT| < 5e-5)");
}

TEST(ReportPlotRange, StartTransientIsTheFirstFivePercentOfTheSteps) {
  EXPECT_EQ(start_transient_rows(1), 0u) << "a steady run";
  EXPECT_EQ(start_transient_rows(2), 0u);
  EXPECT_EQ(start_transient_rows(3), 1u);
  EXPECT_EQ(start_transient_rows(24), 1u);
  EXPECT_EQ(start_transient_rows(50), 2u) << "the Wagner case: steps 1 and 2, as sweep.csv leaves out";
  EXPECT_EQ(start_transient_rows(144), 7u);
}

/// Relative tolerance of a computed range bound against the figures worked out by hand.
constexpr double kRangeTolerance = 1e-12;

TEST(ReportPlotRange, DefaultRangeLeavesOutTheImpulsiveStartsSpike) {
  // The Wagner case's CD: 0.225 at step 1, then 0.0121 falling to 0.0015. The transient window
  // (x_max) holds two steps; only the first is a spike.
  const std::vector<double> t{0.2, 0.4, 0.6, 0.8, 1.0, 1.2};
  const std::vector<double> cd{0.225, 0.0121, 0.0105, 0.0060, 0.0030, 0.0015};
  const auto range = range_after_start({{&t, &cd}}, 0.4, kRoundOffCoefficient);
  ASSERT_TRUE(range.has_value());
  EXPECT_EQ(range->x_end, 0.2) << "step 2 belongs to the run";
  const double height = (0.0121 - 0.0015) * (1.0 + 2.0 * kRangePad);
  const double centre = 0.5 * (0.0121 + 0.0015);
  EXPECT_NEAR(range->lo, centre - 0.5 * height, kRangeTolerance);
  EXPECT_NEAR(range->hi, centre + 0.5 * height, kRangeTolerance);
  EXPECT_EQ(range->extreme, 0.225);

  // Wagner's CL: 0.89 at step 1, 0.31 at step 2 (Wagner's half of the final lift), rising to
  // 0.54: the dip at step 2 is the run's, only the spike is left out.
  const std::vector<double> cl{0.892, 0.314, 0.335, 0.41, 0.48, 0.536};
  const auto lift = range_after_start({{&t, &cl}}, 0.4, kRoundOffCoefficient);
  ASSERT_TRUE(lift.has_value());
  EXPECT_EQ(lift->x_end, 0.2);
  EXPECT_LT(lift->lo, 0.314);

  // A start within kSpikeRatio of the rest is shown: nothing to leave out.
  const std::vector<double> gentle{0.013, 0.0121, 0.0105, 0.0060, 0.0030, 0.0015};
  EXPECT_FALSE(range_after_start({{&t, &gentle}}, 0.4, kRoundOffCoefficient).has_value());
  // Everything at round-off: no default range of its own (a fixed axis).
  const std::vector<double> noise{3e-15, -1e-16, 2e-16, 0.0, 1e-16, -2e-16};
  EXPECT_FALSE(range_after_start({{&t, &noise}}, 0.4, kRoundOffCoefficient).has_value());
  // Peeling stops before the last point: something must remain.
  const std::vector<double> t2{0.2, 0.4};
  const std::vector<double> two{0.9, 0.1};
  EXPECT_EQ(range_after_start({{&t2, &two}}, 0.4, kRoundOffCoefficient)->x_end, 0.2);

  // A sphere's drag: a spike of 6.55, then round-off; drawn flat on a band around zero.
  const std::vector<double> sphere{6.55, -2e-16, 1.6e-16, 1e-17, -3e-17, 2e-16};
  const auto flat = range_after_start({{&t, &sphere}}, 0.4, kRoundOffCoefficient);
  ASSERT_TRUE(flat.has_value());
  EXPECT_EQ(flat->x_end, 0.2);
  EXPECT_NEAR(flat->hi, 0.5 * kMinRangeFraction * 6.55, kRangeTolerance);
  EXPECT_NEAR(flat->lo, -flat->hi, kRangeTolerance);

  // Constant after the start: a band of kMinRangeFraction of the level.
  const std::vector<double> level{0.9, 0.5, 0.5, 0.5, 0.5, 0.5};
  const auto band = range_after_start({{&t, &level}}, 0.4, kRoundOffCoefficient);
  ASSERT_TRUE(band.has_value());
  EXPECT_NEAR(band->hi - band->lo, kMinRangeFraction * 0.5, kRangeTolerance);

  // Two runs (two time steps), each judged against itself within the longer of their windows
  // (one step each: t <= 0.2): the finer run's spike at t = 0.1 goes; gaps are skipped.
  const std::vector<double> t3{0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const std::vector<double> cd3{0.45, kNan, 0.0130, 0.0100, 0.0080, 0.0060};
  const auto both = range_after_start({{&t, &cd}, {&t3, &cd3}}, 0.2, kRoundOffCoefficient);
  ASSERT_TRUE(both.has_value());
  EXPECT_EQ(both->x_end, 0.2);
  EXPECT_GT(both->hi, 0.0130);
  EXPECT_LT(both->hi, 0.0140);
  EXPECT_EQ(both->extreme, 0.45);
}

// --- encoding ---------------------------------------------------------------------------------

TEST(ReportSpectrum, HarmonicsOfAKnownSignalOverItsLastPeriod) {
  // Cp = 0.2 + 0.1 sin(W t) + 0.3 cos(4 W t + 0.7) sampled 48 times a revolution over 2.5
  // revolutions: the last revolution gives the mean, 0.1 at 1/rev (phase -pi/2), 0.3 at 4/rev
  // (phase 0.7) and nothing elsewhere, to round-off.
  constexpr double kRoundOff = 1e-12;
  const double hz = 35.0, dt = 1.0 / (48 * hz);
  std::vector<double> t, v;
  for (int k = 0; k <= 120; ++k) {
    t.push_back(k * dt);
    const double w = 2.0 * M_PI * hz * t.back();
    v.push_back(0.2 + 0.1 * std::sin(w) + 0.3 * std::cos(4.0 * w + 0.7));
  }
  const Harmonics h = last_period_harmonics(t, v, hz, 12);
  ASSERT_TRUE(h.problem.empty()) << h.problem;
  EXPECT_EQ(h.samples, 48);
  ASSERT_EQ(h.amplitude.size(), 13u);
  double worst = 0.0;
  for (std::size_t n = 0; n < h.amplitude.size(); ++n) {
    const double expected = n == 0 ? 0.2 : n == 1 ? 0.1 : n == 4 ? 0.3 : 0.0;
    worst = std::max(worst, std::abs(h.amplitude[n] - expected));
  }
  EXPECT_LE(worst, kRoundOff);
  EXPECT_NEAR(std::remainder(h.phase[1] + M_PI / 2, 2 * M_PI), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(h.phase[4] - 0.7, 2 * M_PI), 0.0, 1e-9);
  std::printf("harmonics of a known signal: largest amplitude error %.2e (tolerance %.0e)\n", worst, kRoundOff);

  // A step that does not divide the period, and a run shorter than one period, say so.
  EXPECT_FALSE(last_period_harmonics(t, v, hz * 1.01, 12).problem.empty());
  EXPECT_NE(last_period_harmonics(std::vector<double>(t.begin(), t.begin() + 20),
                                  std::vector<double>(v.begin(), v.begin() + 20), hz, 12)
                .problem.find("shorter than one period"),
            std::string::npos);
}

TEST(ReportEncode, Base64MatchesRfc4648Vectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x10", 3)), "/wAQ");
}

TEST(ReportEncode, InlineJsonCannotCloseItsScriptElement) {
  const std::string j = inline_json(R"({"name":"</script><script>alert(1)</script>"})");
  EXPECT_EQ(j.find('<'), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(j)["name"], "</script><script>alert(1)</script>");
  EXPECT_THROW((void)checked_inline_script("var a = '</script>';", "x.js"), ReportIoError);
  EXPECT_THROW((void)checked_inline_script("<!-- x", "x.js"), ReportIoError);
  EXPECT_NO_THROW((void)checked_inline_script("var a = 1 < 2;", "x.js"));
}

TEST(ReportEncode, MimeTypesByExtension) {
  EXPECT_EQ(mime_type("frames/step_000001.png"), "image/png");
  EXPECT_EQ(mime_type("animation.MP4"), "video/mp4");
  EXPECT_EQ(mime_type("animation.avi"), "video/x-msvideo");
  EXPECT_EQ(mime_type("x.bin"), "application/octet-stream");
}

// --- validation.json ----------------------------------------------------------------------------

TEST(ReportValidation, ComputesErrorAndPassWhenNotGiven) {
  const std::string d = scratch("validation");
  write_text(d + "/ref.csv", "# comment\ns,phi\n0,0.5\n1,0.6\n");
  write_text(d + "/validation.json", R"({"schema_version": 1,
    "checks": [{"name": "a", "expected": 2.0, "measured": 2.1, "error_kind": "relative", "tolerance": 0.04},
               {"name": "b", "expected": 0, "measured": 1e-12, "tolerance": 1e-9},
               {"name": "c", "expected": 1, "measured": null, "tolerance": 1},
               {"name": "d", "expected": 1, "measured": 5, "tolerance": 0.1, "error": 0.01, "pass": true}],
    "curves": [{"name": "w", "x_label": "s", "y_label": "phi", "csv": "ref.csv", "x_column": "s", "y_column": "phi",
                "against": "wing.CL", "x_scale": 2}]})");
  const snapshot::Validation v = snapshot::read_validation(d + "/validation.json", d);
  ASSERT_EQ(v.checks.size(), 4u);
  EXPECT_NEAR(v.checks[0].error, 0.05, kComputedErrorTolerance);
  EXPECT_FALSE(v.checks[0].pass);
  EXPECT_EQ(v.checks[1].error_kind, "absolute");
  EXPECT_TRUE(v.checks[1].pass);
  EXPECT_TRUE(std::isnan(v.checks[2].measured));
  EXPECT_FALSE(v.checks[2].pass) << "a NaN measurement never passes";
  EXPECT_TRUE(v.checks[3].pass) << "given error and pass are kept";
  ASSERT_EQ(v.curves.size(), 1u);
  EXPECT_EQ(v.curves[0].x, (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(v.curves[0].x_scale, 2.0);
  EXPECT_EQ(v.curves[0].reference_label, "reference");
}

TEST(ReportValidation, CurvesOfOneNameShareAPlotAndLevelsSpanTheRun) {
  // Two references of one name (limits above and below) over one measured curve; each given at
  // two times beyond the run, so each is drawn from the run's first to its last time.
  const std::string d = scratch("validation_levels");
  testing::SyntheticRunOptions o;
  o.steps = 4;
  o.frames = o.validation = false;
  testing::write_unsteady_fixture(d, o);
  write_text(d + "/validation.json", R"({"schema_version": 1, "checks": [],
    "curves": [{"name": "limits", "x_label": "time [s]", "y_label": "CL", "reference_label": "upper",
                "x": [-1, 10], "y": [0.5, 0.5], "against": "aircraft.wing.CL"},
               {"name": "limits", "x_label": "time [s]", "y_label": "CL", "reference_label": "lower",
                "x": [-1, 10], "y": [-0.5, -0.5], "against": "aircraft.wing.CL"}]})");
  const RenderedReport r = render_report({d}, "", pinned());
  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  int found = 0;
  for (const auto& [id, plot] : data["plots"].items()) {
    if (plot["group"] != "validation") continue;
    ++found;
    EXPECT_EQ(plot["labels"], nlohmann::json::array({"time [s]", "upper", "lower", "upanel aircraft.wing.CL"}));
    const std::string csv = plot["csv"].get<std::string>();
    const std::string first = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
    const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
    EXPECT_EQ(first.substr(first.find(','), 10), ",0.5,-0.5,") << "the levels start with the run: " << first;
    EXPECT_EQ(last.substr(last.find(','), 10), ",0.5,-0.5,") << "and end with it: " << last;
  }
  EXPECT_EQ(found, 1) << "one plot for the two curves of one name";
}

TEST(ReportValidation, ErrorsNameTheKey) {
  const std::string d = scratch("validation_errors");
  const auto message = [&](const std::string& json) {
    write_text(d + "/validation.json", json);
    try {
      (void)snapshot::read_validation(d + "/validation.json", d);
    } catch (const IoError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message(R"({"checks": []})").find("schema_version: missing"), std::string::npos);
  EXPECT_NE(message(R"({"schema_version": 2})").find("newer than this upanel reads"), std::string::npos);
  EXPECT_NE(message(R"({"schema_version": 1, "checks": [{"name": "a", "expected": 1, "tolerance": 1}]})")
                .find("checks[0].measured: missing"),
            std::string::npos);
  EXPECT_NE(
      message(R"({"schema_version": 1, "checks": [{"name": "a", "expected": "1", "measured": 1, "tolerance": 1}]})")
          .find("checks[0].expected: expected a number"),
      std::string::npos);
  EXPECT_NE(
      message(
          R"({"schema_version": 1, "checks": [{"name": "a", "expected": 1, "measured": 1, "tolerance": 1, "error_kind": "ratio"}]})")
          .find("checks[0].error_kind"),
      std::string::npos);
  EXPECT_NE(
      message(
          R"({"schema_version": 1, "curves": [{"name": "c", "x_label": "x", "y_label": "y", "x": [1, 2], "y": [1]}]})")
          .find("curves[0]: \"x\" has 2 values, \"y\" 1"),
      std::string::npos);
  EXPECT_NE(
      message(
          R"({"schema_version": 1, "curves": [{"name": "c", "x_label": "x", "y_label": "y", "csv": "none.csv", "x_column": "s", "y_column": "phi"}]})")
          .find("none.csv: No such file"),
      std::string::npos);
}

// --- run data and labels ------------------------------------------------------------------------

TEST(ReportRunData, FindsOptionalFilesAndFramesThroughTheManifest) {
  const RunData r = read_run_data(fixture("flyby"));
  EXPECT_EQ(r.sections.size(), 12u * 8u);  // wing 8 + tail 4 strips, 8 steps
  ASSERT_TRUE(r.probes.has_value());
  EXPECT_EQ(r.probes->names, (std::vector<std::string>{"wing_root_upper.Cp", "balloon_top.Cp"}));
  ASSERT_TRUE(r.validation.has_value());
  EXPECT_EQ(r.validation->checks.size(), 3u);
  ASSERT_EQ(r.frames.size(), 3u);  // steps 1, 4, 8
  EXPECT_EQ(r.frames[1].step, 4);
  EXPECT_NEAR(r.frames[1].time, 0.4, kExact);
  EXPECT_TRUE(r.video.empty());
  EXPECT_NE(r.last_snapshot.find("step_000008.vtp"), std::string::npos);
}

TEST(ReportRunData, LabelsAreUniqueWithinAReport) {
  std::vector<RunData> runs(4);
  runs[0].run.info.case_name = "wagner";
  runs[0].directory = "/runs/dt02";
  runs[1].run.info.case_name = "wagner";
  runs[1].directory = "/runs/dt01";
  runs[2].run.info.case_name = "sphere";
  runs[2].directory = "/a/x";
  runs[3].run.info.case_name = "sphere";
  runs[3].directory = "/b/x";
  assign_labels(runs);
  EXPECT_EQ(runs[0].label, "dt02");
  EXPECT_EQ(runs[1].label, "dt01");
  EXPECT_EQ(runs[2].label, "x (1)");
  EXPECT_EQ(runs[3].label, "x (2)");
}

// --- templates ------------------------------------------------------------------------------------

std::string copy_templates(const std::string& name) {
  const std::string d = scratch(name);
  for (const fs::directory_entry& e : fs::directory_iterator(default_templates_dir()))
    fs::copy_file(e.path(), d + "/" + e.path().filename().string());
  return d;
}

TEST(ReportTemplates, MissingPartialSyntaxErrorAndBadNamesAreTemplateErrors) {
  std::vector<std::string> warnings;
  {
    const std::string d = copy_templates("tpl_missing");
    fs::remove(d + "/plot-figure.mustache");
    try {
      (void)load_assets(d, "/usr/share/javascript", false, warnings);
      FAIL() << "expected TemplateError";
    } catch (const TemplateError& e) {
      EXPECT_NE(std::string(e.what()).find("{{> plot-figure}} is used but does not exist"), std::string::npos)
          << e.what();
    }
  }
  {
    const std::string d = copy_templates("tpl_syntax");
    write_text(d + "/data-table.mustache", "{{#rows}}unclosed");
    EXPECT_THROW((void)load_assets(d, "/usr/share/javascript", false, warnings), TemplateError);
  }
  {
    const std::string d = copy_templates("tpl_name");
    write_text(d + "/table.mustache", "x");
    EXPECT_THROW((void)load_assets(d, "/usr/share/javascript", false, warnings), TemplateError);
  }
  EXPECT_THROW((void)load_assets(kOut + "/no/such/dir", "/usr/share/javascript", false, warnings), TemplateError);
}

TEST(ReportTemplates, PartialsThatIncludeThemselvesAreTemplateErrors) {
  // kainjow expands partials recursively: a cycle overflowed the stack (SIGSEGV) before.
  std::vector<std::string> warnings;
  struct Cycle {
    const char* name;
    std::vector<std::pair<std::string, std::string>> files;
    const char* expected;
  };
  for (const Cycle& c : {Cycle{"self", {{"data-table", "{{> data-table}}"}}, "(data-table -> data-table)"},
                         Cycle{"pair",
                               {{"data-table", "<table>{{> loop-back}}</table>"}, {"loop-back", "{{> data-table}}"}},
                               "(data-table -> loop-back -> data-table)"}}) {
    const std::string d = copy_templates(std::string("tpl_cycle_") + c.name);
    for (const auto& [file, text] : c.files) write_text(d + "/" + file + ".mustache", text);
    try {
      (void)load_assets(d, "/usr/share/javascript", false, warnings);
      ADD_FAILURE() << c.name << ": expected TemplateError";
    } catch (const TemplateError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("includes itself"), std::string::npos) << e.what();
    }
  }
}

TEST(ReportTemplates, UserTemplatesReplaceTheDefaults) {
  const std::string d = copy_templates("tpl_user");
  write_text(d + "/page-header.mustache", "<header><h1 class=\"custom\">{{title}}!</h1></header>");
  ReportOptions o = pinned();
  o.templates_dir = d;
  const RenderedReport r = render_report({fixture("steady")}, "", o);
  EXPECT_NE(r.html.find("<h1 class=\"custom\">wing_and_sphere!</h1>"), std::string::npos);
}

TEST(ReportTemplates, TextFromTheRunIsEscaped) {
  const std::string d = scratch("escape") + "/run";
  testing::SyntheticRunOptions o;
  o.steps = 3;
  o.frames = false;
  o.validation = false;
  o.description = "<script>alert('x')</script> & co";
  testing::write_unsteady_fixture(d, o);
  const RenderedReport r = render_report({d}, "", pinned());
  EXPECT_EQ(r.html.find("<script>alert('x')</script>"), std::string::npos);
  EXPECT_NE(r.html.find("&lt;script&gt;alert(&apos;x&apos;)&lt;/script&gt; &amp; co"), std::string::npos);
}

TEST(ReportTemplates, EscapingHoldsForRandomHostileStrings) {
  // Property: whatever a user string holds, in HTML text and in an attribute it reads back as
  // itself after entity decoding and opens no element or attribute; as script data it cannot
  // close its <script> element and parses back as itself. 3000 strings drawn (fixed seed) from
  // the characters and fragments that break pages.
  const std::vector<std::string> atoms = {"<",        ">",     "&",   "\"",   "'",           "/",  "`", "=",  " ",
                                          "script",   "<!--",  "-->", "</",   "onerror=",    "\\", "a", "\n", "\u2028",
                                          "\xce\xb1", "&amp;", "]]>", "<img", "javascript:", "{{", "}}"};
  Assets assets;
  assets.main_template =
      "<p title=\"{{title}}\">[{{title}}]</p><script type=\"application/json\" id=\"d\">{{{data_json}}}</script>";
  std::mt19937 random(20261224);
  const auto decode = [](std::string t) {
    const std::vector<std::pair<std::string, std::string>> entities = {
        {"&lt;", "<"},  {"&gt;", ">"},   {"&quot;", "\""}, {"&apos;", "'"},
        {"&#39;", "'"}, {"&#x27;", "'"}, {"&amp;", "&"}};
    std::string out;
    for (std::size_t i = 0; i < t.size();) {
      bool matched = false;
      for (const auto& [e, c] : entities)
        if (t.compare(i, e.size(), e) == 0) {
          out += c;
          i += e.size();
          matched = true;
          break;
        }
      if (!matched) out += t[i++];
    }
    return out;
  };
  for (int n = 0; n < 3000; ++n) {
    std::string s;
    const int parts = 1 + static_cast<int>(random() % 12);
    for (int k = 0; k < parts; ++k) s += atoms[random() % atoms.size()];
    ReportView v;
    v.title = s;
    v.data_json = inline_json(nlohmann::json(s).dump());
    const std::string html = render_html(v, assets);
    const std::string attribute_start = "<p title=\"";
    ASSERT_EQ(html.rfind(attribute_start, 0), 0u) << html;
    const std::size_t attribute_end = html.find('"', attribute_start.size());
    ASSERT_NE(attribute_end, std::string::npos) << html;
    const std::string attribute = html.substr(attribute_start.size(), attribute_end - attribute_start.size());
    ASSERT_EQ(html.compare(attribute_end, 3, "\">["), 0) << "the attribute ended early: " << html;
    const std::size_t text_end = html.find("]</p>", attribute_end);
    ASSERT_NE(text_end, std::string::npos) << html;
    const std::string text = html.substr(attribute_end + 3, text_end - attribute_end - 3);
    const std::string script_start = "<script type=\"application/json\" id=\"d\">";
    const std::size_t data_at = html.find(script_start, text_end);
    ASSERT_NE(data_at, std::string::npos) << html;
    const std::size_t data_begin = data_at + script_start.size();
    const std::size_t data_end = html.rfind("</script>");
    const std::string data = html.substr(data_begin, data_end - data_begin);
    EXPECT_EQ(attribute.find_first_of("<>\"'"), std::string::npos) << "attribute of " << s << ": " << attribute;
    EXPECT_EQ(text.find_first_of("<>"), std::string::npos) << "text of " << s << ": " << text;
    EXPECT_EQ(decode(attribute), s);
    EXPECT_EQ(decode(text), s);
    EXPECT_EQ(data.find("</"), std::string::npos) << data;
    EXPECT_EQ(data.find("<!--"), std::string::npos) << data;
    EXPECT_EQ(nlohmann::json::parse(data).get<std::string>(), s);
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(ReportTemplates, MissingLibrariesAreWarningsAndThePageSaysSo) {
  ReportOptions o = pinned();
  o.javascript_dir = kOut + "/no-javascript-here";
  const RenderedReport r = render_report({fixture("flyby")}, "", o);
  ASSERT_GE(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("libjs-dygraphs"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[1].find("libjs-three"), std::string::npos) << r.warnings[1];
  EXPECT_EQ(r.html.find("data-inline=\"dygraphs\""), std::string::npos);
  EXPECT_EQ(r.html.find("id=\"view3d\""), std::string::npos) << "no 3-D view without three.js";
  EXPECT_NE(r.html.find("need JavaScript and libjs-dygraphs"), std::string::npos);
}

// --- the page -------------------------------------------------------------------------------------

TEST(ReportPage, SelfContainedNoExternalUrlsInAttributes) {
  const RenderedReport r = render_report({fixture("flyby")}, "", pinned());
  for (const char* bad : {"src=\"http", "href=\"http", "src=\"//", "href=\"//", "url(http", "@import"})
    EXPECT_EQ(r.html.find(bad), std::string::npos) << bad;
  EXPECT_EQ(r.html.find("sourceMappingURL"), std::string::npos) << "inlined libraries must not name map files";
  EXPECT_NE(r.html.find("data-inline=\"dygraphs\""), std::string::npos);
  EXPECT_NE(r.html.find("src=\"data:image/png;base64,"), std::string::npos);
}

TEST(ReportPage, SteadyRunTabulatesLoadsInsteadOfPlottingOnePoint) {
  const RenderedReport r = render_report({fixture("steady")}, "", pinned());
  EXPECT_NE(r.html.find("A steady solve has one loads row"), std::string::npos);
  EXPECT_EQ(r.html.find("Time histories"), std::string::npos);
  EXPECT_NE(r.html.find("No frames rendered. Render them with <code>upanel render "), std::string::npos);
  EXPECT_NE(r.html.find(">0.39633<"), std::string::npos);
}

/// Two short unsteady runs in d/a and d/b, b's lift 1.2 times a's, without frames or validation.
void write_two_runs(const std::string& d) {
  testing::SyntheticRunOptions a, b;
  a.steps = b.steps = 4;
  a.frames = b.frames = a.validation = b.validation = false;
  b.lift_scale = 1.2;
  testing::write_unsteady_fixture(d + "/a", a);
  testing::write_unsteady_fixture(d + "/b", b);
}

TEST(ReportPage, ComparisonHasOneLegendEntryPerRun) {
  const std::string d = scratch("comparison");
  write_two_runs(d);
  const RenderedReport r = render_report({d + "/a", d + "/b"}, d + "/comparison.html", pinned());
  EXPECT_TRUE(r.comparison);
  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  bool found = false;
  for (const auto& [id, plot] : data["plots"].items()) {
    const std::string csv = plot["csv"].get<std::string>();
    if (csv.rfind("time [s],", 0) != 0 || plot["y_label"] != "CL [\u2013]") continue;
    // One series per run, labelled by directory (same case name) in the legend; the CSV
    // download names the run and the loads.csv column.
    EXPECT_EQ(plot["labels"], nlohmann::json::array({"time [s]", "a", "b"}));
    const std::string header = csv.substr(0, csv.find('\n'));
    EXPECT_TRUE(header.rfind("time [s],a: ", 0) == 0 && header.find(".CL,b: ") != std::string::npos &&
                header.size() > 3 && header.compare(header.size() - 3, 3, ".CL") == 0)
        << header;
    found = true;
  }
  EXPECT_TRUE(found);
}

TEST(ReportPage, SectionLoadsHaveOneLinePerComponent) {
  // The wing and the tail of one body are two lines against each one's own span station, not
  // one line zig-zagging through both (the tail's stations lie within the wing's).
  const RenderedReport r = render_report({fixture("flyby")}, "", pinned());
  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  int found = 0;
  for (const auto& [id, plot] : data["plots"].items()) {
    if (plot["group"] != "sections-aircraft") continue;
    const std::string csv = plot["csv"].get<std::string>();
    const std::string header = csv.substr(0, csv.find('\n'));
    if (plot["y_label"] == "Cl [\u2013]") {
      EXPECT_EQ(plot["labels"], nlohmann::json::array({"span station [m]", "wing", "tail"}));
      EXPECT_EQ(header, "span station [m],aircraft.wing.Cl,aircraft.tail.Cl");
      ++found;
    } else {
      EXPECT_NE(header.find("aircraft.wing.c*Cl/c_ref"), std::string::npos) << header;
      EXPECT_NE(header.find("aircraft.tail.c*Cl/c_ref"), std::string::npos) << header;
      ++found;
    }
  }
  EXPECT_EQ(found, 2);
}

TEST(ReportPage, ComparisonOverlaysEveryRunsCut) {
  // The paper's Fig. 9 in form: one plot per cut with a line per run (rotor on at one time,
  // rotor off), -Cp up, against s; the CSV download names run, cut and step.
  const std::string d = scratch("cuts");
  write_two_runs(d);
  const RenderedReport r = render_report({d + "/a", d + "/b"}, d + "/comparison.html", pinned());
  EXPECT_NE(r.html.find("Surface cuts"), std::string::npos);
  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  int found = 0;
  for (const auto& [id, plot] : data["plots"].items()) {
    if (plot["group"] != "cuts") continue;
    ++found;
    EXPECT_EQ(plot["labels"], nlohmann::json::array({"s [m]", "a, t = 0.4 s", "b, t = 0.4 s"}));
    const std::string csv = plot["csv"].get<std::string>();
    EXPECT_EQ(csv.substr(0, csv.find('\n')), "s [m],a: top.step=4.-Cp,b: top.step=4.-Cp");
    // s = 0: -Cp = 0.5 lift_scale.
    EXPECT_NE(csv.find("\n0,0.5,0.6\n"), std::string::npos) << csv;
  }
  EXPECT_EQ(found, 1);
}

TEST(ReportPage, ReferenceDataOfACutOrAStationIsDrawnOnItsPlot) {
  // A validation entry against a cut or a chordwise station also draws its reference on the
  // cut's or the station's own plot, in that plot's -Cp (the entry's scale undone).
  const std::string d = scratch("reference_overlay");
  testing::SyntheticRunOptions o;
  o.steps = 4;
  o.frames = o.validation = false;
  testing::write_unsteady_fixture(d, o);
  write_text(d + "/validation.json", R"({"schema_version": 1, "checks": [],
    "curves": [{"name": "cut", "x_label": "s", "y_label": "Cp", "reference_label": "measured taps",
                "x": [-1, 0, 1], "y": [1, -2, 1], "y_scale": 2, "against": "cut:top"},
               {"name": "station", "x_label": "x/c", "y_label": "Cp", "reference_label": "wind tunnel",
                "x": [0.1, 0.9], "y": [-1, 0], "against": "chordwise:aircraft.wing@0.5:upper"}]})");
  const RenderedReport r = render_report({d}, "", pinned());
  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  int cut = 0, station = 0;
  for (const auto& [id, plot] : data["plots"].items()) {
    const nlohmann::json& labels = plot["labels"];
    const std::string csv = plot["csv"].get<std::string>();
    if (plot["group"] == "cuts") {
      ++cut;
      EXPECT_EQ(labels.back(), "measured taps");
      EXPECT_NE(csv.find("\n0,0.5,1\n"), std::string::npos) << "-(-2) / 2 at s = 0: " << csv;
    }
    if (plot["group"] == "chordwise" && std::find(labels.begin(), labels.end(), "wind tunnel") != labels.end())
      ++station;
  }
  EXPECT_EQ(cut, 1);
  EXPECT_EQ(station, 1) << "only the plot of the wing's station 0.5 (root and mid span share one plot)";
}

/// The plots of `group` in the page's data by their y label.
std::map<std::string, nlohmann::json> plots_by_y_label(const nlohmann::json& data, const std::string& group) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& [id, plot] : data["plots"].items())
    if (plot["group"] == group) out[plot["y_label"].get<std::string>()] = plot;
  return out;
}

/// The CSV's row whose first cell is `x`, split at its commas ("" for an empty cell).
std::vector<std::string> csv_row_at(const std::string& csv, const std::string& x) {
  const std::size_t at = csv.find("\n" + x + ",");
  if (at == std::string::npos) return {};
  const std::string line = csv.substr(at + 1, csv.find('\n', at + 1) - at - 1);
  std::vector<std::string> cells;
  std::size_t from = 0;
  for (std::size_t comma = line.find(',');; comma = line.find(',', from)) {
    cells.push_back(line.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
    if (comma == std::string::npos) break;
    from = comma + 1;
  }
  return cells;
}

TEST(ReportPage, FlightSectionPlotsTheFreeBodysMotionAndTabulatesItsExtremes) {
  // flight.csv of the fixture (fixtures.hpp): the aircraft rolls, pitches up and back, sinks;
  // yaw, lateral position and the rates q, r are held. Plots of what changes, against time, in
  // the units and sign conventions they are labelled with; a note names what stays constant.
  const std::string d = scratch("flight");
  testing::SyntheticRunOptions o;
  o.steps = 8;
  o.frames = false;
  o.validation = false;
  o.flight = true;
  testing::write_unsteady_fixture(d, o);
  write_text(d + "/validation.json", R"({"schema_version": 1, "checks": [],
    "curves": [{"name": "roll rate", "x_label": "t [s]", "y_label": "p [rad/s]", "reference_label": "predicted",
                "x": [0, 1], "y": [0.1, 0.05], "against": "flight:aircraft.p"}]})");
  const RenderedReport r = render_report({d}, "", pinned());
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_NE(r.html.find("<section id=\"flight\">\n  <h2>Flight</h2>"), std::string::npos);
  EXPECT_NE(r.html.find("<a href=\"#flight\">Flight</a>"), std::string::npos);
  EXPECT_LT(r.html.find("id=\"loads\""), r.html.find("id=\"flight\"")) << "after the loads";
  EXPECT_NE(r.html.find("positive roll raises the right wing"), std::string::npos);

  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  const std::map<std::string, nlohmann::json> plots = plots_by_y_label(data, "flight");
  std::set<std::string> labels;
  for (const auto& [y, plot] : plots) labels.insert(y);
  EXPECT_EQ(labels,
            (std::set<std::string>{"\u03c6 [deg]", "\u03b8 [deg]", "z \u2212 z\u2080 [m]", "p [deg/s]", "n [\u2013]"}))
      << "yaw, y, q and r never change";
  for (const auto& [y, plot] : plots) EXPECT_EQ(plot["x_label"], "time [s]") << y;
  const std::string roll = plots.at("\u03c6 [deg]")["csv"];
  EXPECT_EQ(roll.substr(0, roll.find('\n')), "time [s],aircraft.roll_deg");
  EXPECT_EQ(plots.at("\u03c6 [deg]")["labels"], nlohmann::json::array({"time [s]", "aircraft"}));
  // Altitude change from the first row: z = 1 - t^2 / 2, so -0.315 m at t = 0.8 s.
  const std::vector<std::string> dz = csv_row_at(plots.at("z \u2212 z\u2080 [m]")["csv"], "0.8");
  ASSERT_EQ(dz.size(), 2u);
  EXPECT_NEAR(std::stod(dz[1]), -0.315, 1e-12);
  // p in deg/s, and the reference of flight:aircraft.p drawn on its plot in deg/s too.
  const nlohmann::json& p = plots.at("p [deg/s]");
  EXPECT_EQ(p["labels"], nlohmann::json::array({"time [s]", "aircraft", "predicted"}));
  const std::vector<std::string> p_end = csv_row_at(p["csv"], "0.8");
  ASSERT_EQ(p_end.size(), 3u);
  EXPECT_NEAR(std::stod(p_end[1]), 0.1 / 1.8 * 180.0 / M_PI, 1e-12);
  const std::vector<std::string> ref = csv_row_at(p["csv"], "0");
  ASSERT_EQ(ref.size(), 3u);
  EXPECT_EQ(ref[1], "") << "no measured point at t = 0";
  EXPECT_NEAR(std::stod(ref[2]), 0.1 * 180.0 / M_PI, 1e-12);
  // nz with nx and ny hidden until ticked; the impulsive start's nz = 50 left out of the range.
  const nlohmann::json& n = plots.at("n [\u2013]");
  EXPECT_EQ(n["labels"], nlohmann::json::array({"time [s]", "nz", "nx", "ny"}));
  EXPECT_EQ(n["visibility"], nlohmann::json::array({true, false, false}));
  EXPECT_TRUE(n.contains("start")) << "the start spike gets its toggle";
  // The measured curve of the validation entry comes from flight.csv too.
  bool validation_plot = false;
  for (const auto& [id, plot] : data["plots"].items())
    if (plot["group"] == "validation") {
      validation_plot = true;
      EXPECT_EQ(plot["labels"], nlohmann::json::array({"t [s]", "predicted", "upanel flight:aircraft.p"}));
    }
  EXPECT_TRUE(validation_plot);

  // The table: start, end, extremes and when; the constant quantities named once.
  for (const char* text :
       {"aircraft: start, end and extremes over the run (flight.csv).", "Start, t = 0.1 s", "End, t = 0.8 s",
        ">largest |\u03c6|<", ">4.44<", ">largest |\u03b8|<", ">2.00<", ">0.4 s<", ">largest loss z\u2080 \u2212 z<",
        ">0.315<", ">lowest<", ">1.167<", ">0.2 s<", ">highest<", ">1.444<",
        "Constant throughout, so neither tabulated nor plotted: yaw \u03c8 = 0\u00b0, lateral deviation y \u2212 "
        "y\u2080 = 0 m, pitch rate q = 0 deg/s and yaw rate r = 0 deg/s.",
        "nz leaves out the first step of the impulsive start"})
    EXPECT_NE(r.html.find(text), std::string::npos) << text;
  EXPECT_EQ(r.html.find(">50.000<"), std::string::npos) << "the impulse is no extreme of nz";
}

TEST(ReportPage, FlightComparisonHasOneLinePerRunAndATablePerRun) {
  const std::string d = scratch("flight_comparison");
  testing::SyntheticRunOptions a, b;
  a.steps = b.steps = 4;
  a.frames = b.frames = a.validation = b.validation = false;
  a.flight = b.flight = true;
  b.lift_scale = 1.2;
  testing::write_unsteady_fixture(d + "/a", a);
  testing::write_unsteady_fixture(d + "/b", b);
  testing::SyntheticRunOptions c = a;
  c.flight = false;
  testing::write_unsteady_fixture(d + "/c", c);
  const RenderedReport r = render_report({d + "/a", d + "/b", d + "/c"}, "", pinned());
  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  const std::map<std::string, nlohmann::json> plots = plots_by_y_label(data, "flight");
  ASSERT_EQ(plots.size(), 5u);
  for (const auto& [y, plot] : plots) {
    EXPECT_EQ(plot["labels"].size(), 3u) << y << ": the runs with flight.csv, no nx, ny";
    EXPECT_EQ(plot["labels"][1], "a") << y;
    EXPECT_EQ(plot["labels"][2], "b") << y;
  }
  const std::string roll = plots.at("\u03c6 [deg]")["csv"];
  EXPECT_EQ(roll.substr(0, roll.find('\n')), "time [s],a: aircraft.roll_deg,b: aircraft.roll_deg");
  std::size_t tables = 0;
  for (std::size_t at = r.html.find("Start, end and extremes over the run"); at != std::string::npos;
       at = r.html.find("Start, end and extremes over the run", at + 1))
    ++tables;
  EXPECT_EQ(tables, 2u);
  EXPECT_NE(r.html.find("Constant throughout for every free body, so not plotted: yaw"), std::string::npos);
}

TEST(ReportPage, NoFlightSectionWithoutFlightCsv) {
  const RenderedReport r = render_report({fixture("flyby")}, "", pinned());
  EXPECT_EQ(r.html.find("id=\"flight\""), std::string::npos);
  EXPECT_EQ(r.html.find("#flight"), std::string::npos);
}

TEST(ReportPage, CostPlotsFollowStepsCsv) {
  // steps.csv: the GMRES iterations, the residual (as log10), the wake size and the time by
  // phase per step; phases a run never entered are left out.
  const RenderedReport r = render_report({fixture("flyby")}, "", pinned());
  EXPECT_NE(r.html.find("Convergence and cost per step"), std::string::npos);
  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  std::set<std::string> headers;
  for (const auto& [id, plot] : data["plots"].items())
    if (plot["group"] == "cost") {
      const std::string csv = plot["csv"].get<std::string>();
      headers.insert(csv.substr(0, csv.find('\n')));
      if (plot["y_label"] == "panels") {
        // The last row: step 8 of the fixture, 12 panels shed a step.
        const std::string last = csv.substr(csv.rfind('\n', csv.size() - 2) + 1);
        EXPECT_EQ(last, "0.8,96\n");
      }
    }
  EXPECT_EQ(headers, (std::set<std::string>{"time [s],iterations", "time [s],log10(residual)", "time [s],wake_panels",
                                            "time [s],seconds,seconds.wake_influence,seconds.solve,seconds.rollup"}));
}

TEST(ReportPage, GeometrySharedByEveryRunIsShownOnce) {
  // Members of a sweep over a flow parameter have one geometry: one set of columns. Runs of
  // different geometry keep theirs, one per run and body.
  const std::string d = scratch("shared_geometry");
  write_two_runs(d);
  const std::string same = render_report({d + "/a", d + "/b"}, "", pinned()).html;
  EXPECT_NE(same.find("dimensionless with, the same in every run."), std::string::npos);
  EXPECT_EQ(same.find(">a: aircraft<"), std::string::npos);
  const std::string different = render_report({d + "/a", fixture("steady")}, "", pinned()).html;
  EXPECT_EQ(different.find("the same in every run"), std::string::npos);
  EXPECT_NE(different.find(": aircraft</th>"), std::string::npos) << "a column per run, named by it";
}

TEST(ReportPage, CsvDownloadsNameTheirDataAsTheRunDirectoryDoes) {
  const std::string d = scratch("downloads") + "/run";
  testing::SyntheticRunOptions o;
  o.steps = 4;
  o.frames = o.validation = false;
  testing::write_unsteady_fixture(d, o);
  const RenderedReport r = render_report({d}, d + "/report.html", pinned());
  const nlohmann::json data = page_data(r.html);
  ASSERT_FALSE(data.is_null());
  const snapshot::LoadsTable loads = snapshot::read_loads_csv(d + "/loads.csv");
  int time_plots = 0;
  for (const auto& [id, plot] : data["plots"].items()) {
    const std::string csv = plot["csv"].get<std::string>();
    const std::string header = csv.substr(0, csv.find('\n'));
    if (header.rfind("time [s],", 0) != 0) continue;
    ++time_plots;
    // Every data column of a time plot is a loads.csv (or probes.csv, steps.csv) column, by its name.
    std::size_t from = std::string("time [s],").size();
    while (from <= header.size()) {
      const std::size_t comma = std::min(header.find(',', from), header.size());
      const std::string name = header.substr(from, comma - from);
      const bool known = std::find(loads.names.begin(), loads.names.end(), name) != loads.names.end() ||
                         (name.size() > 3 && name.compare(name.size() - 3, 3, ".Cp") == 0) || name == "iterations" ||
                         name == "log10(residual)" || name == "wake_panels" ||
                         name.rfind("seconds", 0) == 0;  // steps.csv
      EXPECT_TRUE(known) << "column '" << name << "' of " << header;
      from = comma + 1;
    }
  }
  EXPECT_GT(time_plots, 3);
}

TEST(ReportPage, WriteReportRecordsItselfInTheManifest) {
  const std::string d = scratch("write") + "/run";
  testing::SyntheticRunOptions o;
  o.steps = 3;
  o.frames = false;
  testing::write_unsteady_fixture(d, o);
  const ReportResult r = write_report({d}, "", pinned());
  EXPECT_TRUE(r.recorded);
  EXPECT_EQ(r.file, fs::absolute(d + "/report.html").lexically_normal().string());
  EXPECT_EQ(r.bytes, fs::file_size(r.file));
  const snapshot::RunDirectory run = snapshot::read_run_directory(d);
  bool listed = false;
  for (const auto& [k, v] : run.info.products) listed = listed || (k == "report" && v == "report.html");
  EXPECT_TRUE(listed);
  const ReportResult elsewhere = write_report({d}, scratch("write_elsewhere") + "/x.html", pinned());
  EXPECT_FALSE(elsewhere.recorded) << "a report outside the run directory is not listed in its manifest";
  EXPECT_THROW((void)write_report({}, "", pinned()), std::invalid_argument);
}

TEST(ReportPage, BadValidationFileIsAnIoErrorNamingIt) {
  const std::string d = scratch("badvalidation") + "/run";
  testing::SyntheticRunOptions o;
  o.steps = 2;
  o.frames = false;
  o.validation = false;
  testing::write_unsteady_fixture(d, o);
  write_text(d + "/validation.json", "{\"schema_version\": 1, \"checks\": 3}");
  try {
    (void)render_report({d}, "", pinned());
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("validation.json: checks: expected an array"), std::string::npos) << e.what();
  }
}

TEST(ReportPage, RunKilledBeforeItsFirstStepStillGetsAReport) {
  const std::string d = scratch("killed") + "/run";
  {
    snapshot::RunInfo info;
    info.case_name = "killed";
    info.bodies = {{{"name", "wing"}, {"panels", "4"}}};
    snapshot::RunDirectoryWriter writer(d, info, {"wing.CL", "wing.CD"});  // no step, no finish: "interrupted"
  }
  const RenderedReport r = render_report({d}, "", pinned());
  EXPECT_NE(r.html.find("status-warn\">interrupted"), std::string::npos);
  EXPECT_NE(r.html.find("No loads were written before the run stopped."), std::string::npos);
  EXPECT_NE(r.html.find("no steps written"), std::string::npos);
}

// --- 3-D view ---------------------------------------------------------------------------------------

/// A base64 field of the view's data as values of type T.
template <typename T>
std::vector<T> decoded(const nlohmann::json& field) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(decode_base64(field.get<std::string>(), bytes));
  std::vector<T> out(bytes.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

TEST(ReportView3D, PanelsColoursAndWakeMatchTheSnapshot) {
  snapshot::Snapshot s;
  s.vertices.resize(6, 3);
  s.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0;
  s.faces.resize(3, 4);
  s.faces << 1, 4, 2, -1,  // wake triangle first: the view's meshes are its own, indexed from 0
      0, 1, 2, 3,          // body quad
      1, 4, 2, -1;         // body triangle
  s.kind.resize(3);
  s.kind << 1, 0, 0;
  s.cp.resize(3);
  s.cp << 0.0, -1.0, 0.5;
  s.time = 1.5;
  s.step = 3;
  const std::optional<View3D> v = make_view3d(s, View3DOptions{});
  ASSERT_TRUE(v.has_value());
  const nlohmann::json j = nlohmann::json::parse(v->data_json);
  ASSERT_EQ(j["snapshots"].size(), 1u);
  const nlohmann::json& snap = j["snapshots"][0];
  // Body: vertices 0, 1, 2, 3, 4 in order of first use; the quad and the triangle.
  EXPECT_EQ(snap["body"]["vertices"], 5);
  EXPECT_EQ(decoded<float>(snap["body"]["positions"]),
            (std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0}));
  EXPECT_EQ(decoded<std::int32_t>(j["meshes"][snap["body"]["mesh"].get<int>()]["faces"]),
            (std::vector<std::int32_t>{0, 1, 2, 3, 1, 4, 2, -1}));
  // Cp -1 is the low end of the range (palette entry 0, coolwarm's blue), 0.5 the high end.
  EXPECT_EQ(decoded<unsigned char>(snap["body"]["colours"]), (std::vector<unsigned char>{0, 255}));
  const std::vector<unsigned char> palette = decoded<unsigned char>(j["palette"]);
  ASSERT_EQ(palette.size(), 256u * 3u);
  EXPECT_EQ((std::vector<int>{palette[0], palette[1], palette[2]}), (std::vector<int>{59, 76, 192}));
  EXPECT_EQ((std::vector<int>{palette[765], palette[766], palette[767]}), (std::vector<int>{180, 4, 38}));
  // Wake: its own vertices 1, 4, 2.
  EXPECT_EQ(snap["wake"]["panels"], 1);
  EXPECT_EQ(decoded<float>(snap["wake"]["positions"]), (std::vector<float>{1, 0, 0, 2, 0, 0, 1, 1, 0}));
  EXPECT_EQ(decoded<std::int32_t>(snap["wake"]["faces"]), (std::vector<std::int32_t>{0, 1, 2, -1}));
  EXPECT_TRUE(j["edges"].get<bool>());
  EXPECT_EQ(snap["label"], "t = 1.5 s (step 3)");
  EXPECT_EQ(v->step_label, "t = 1.5 s (step 3)");
  EXPECT_EQ(v->snapshots, 1);
  EXPECT_EQ(v->ticks.front().label, "-1");
  EXPECT_EQ(v->ticks.front().position, "0.0%");
  EXPECT_EQ(v->ticks[2].label, "0");
  EXPECT_EQ(v->ticks[2].position, "50.0%") << "diverging map centred on Cp = 0";
  View3DOptions small;
  small.max_panels = 2;
  EXPECT_FALSE(make_view3d(s, small).has_value());
  small = View3DOptions{};
  small.max_edge_panels = 1;
  EXPECT_FALSE(nlohmann::json::parse(make_view3d(s, small)->data_json)["edges"].get<bool>());
}

TEST(ReportView3D, ChoosesSnapshotsEvenlyWithFirstAndLast) {
  using V = std::vector<std::size_t>;
  EXPECT_EQ(choose_snapshots(3, 24), (V{0, 1, 2}));
  EXPECT_EQ(choose_snapshots(11, 5), (V{0, 3, 5, 8, 10}));
  EXPECT_EQ(choose_snapshots(101, 3), (V{0, 50, 100}));
  EXPECT_EQ(choose_snapshots(7, 1), (V{6})) << "one snapshot: the last";
  EXPECT_EQ(choose_snapshots(0, 4), V{});
}

/// A flat n x n grid of unit body quads with a smooth Cp in [-1.2, 0.9] at `step`.
snapshot::Snapshot cp_grid(int n, int step) {
  snapshot::Snapshot s;
  s.step = step;
  s.vertices.resize((n + 1) * (n + 1), 3);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) s.vertices.row(i * (n + 1) + j) << i, j, 0.0;
  s.faces.resize(n * n, 4);
  s.kind = Eigen::VectorXi::Zero(n * n);
  s.cp.resize(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int f = i * n + j;
      s.faces.row(f) << i * (n + 1) + j, (i + 1) * (n + 1) + j, (i + 1) * (n + 1) + j + 1, i * (n + 1) + j + 1;
      s.cp(f) = 0.9 - 2.1 * (i + 0.5) / n * (j + 0.5) / n;
    }
  return s;
}

TEST(ReportView3D, ColouredByTheRunsRangeSayingWhatLiesBeyond) {
  // Two singular corner panels (a mirror pair at Cp -40.2) on 100 panels: left out of the
  // range, drawn in the end colour, and named under the colour bar.
  snapshot::Snapshot s = cp_grid(10, 8);
  s.cp(0) = s.cp(9) = -40.2;
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (int f = 0; f < 100; ++f)
    if (f != 0 && f != 9) {
      low = std::min(low, s.cp(f));
      high = std::max(high, s.cp(f));
    }
  const std::optional<View3D> own = make_view3d(s, View3DOptions{});
  ASSERT_TRUE(own.has_value());
  EXPECT_EQ(own->ticks.front().label, "\u2264 " + format_significant(low, 3));
  EXPECT_EQ(own->ticks.back().label, format_significant(high, 3)) << "nothing above the range: no sign";
  EXPECT_NE(own->clip_note.find("2 panels below " + format_significant(low, 3) + " (lowest -40.2)"), std::string::npos)
      << own->clip_note;
  // Over a run: the range of every snapshot's panels (step 1 left out), as the frames have it.
  ColourRangeSamples run;
  snapshot::Snapshot wider = cp_grid(10, 4);
  wider.cp *= 1.5;
  snapshot::Snapshot start = cp_grid(10, 1);
  start.cp *= 10.0;
  for (const snapshot::Snapshot* x : {&start, &wider, &s}) add_cp_samples(run, *x);
  const ColourRange range = run.range();
  EXPECT_DOUBLE_EQ(range.min, wider.cp.minCoeff());
  const std::optional<View3D> v = make_view3d(s, View3DOptions{}, range);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->ticks.front().label, "\u2264 " + format_significant(range.min, 3));
  EXPECT_NE(v->clip_note.find("2 panels below"), std::string::npos) << v->clip_note;
  // Every panel within: no note.
  EXPECT_EQ(make_view3d(cp_grid(10, 8), View3DOptions{})->clip_note, "");
}

TEST(ReportView3D, StepsThroughTheRunsSnapshotsOnOneColourRange) {
  // 20 steps with a snapshot every 2 (and at step 1): 11 snapshots, the wake growing.
  const std::string d = scratch("stepping") + "/run";
  testing::SyntheticRunOptions o;
  o.steps = 20;
  o.snapshot_every = 2;
  o.frames = false;
  testing::write_unsteady_fixture(d, o);
  const RunData run = read_run_data(d);
  ASSERT_EQ(run.snapshots.size(), 11u);
  std::vector<std::string> warnings;
  const std::optional<View3D> all = make_run_view3d(run.snapshots, View3DOptions{}, warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_TRUE(all.has_value());
  EXPECT_EQ(all->snapshots, 11);
  EXPECT_EQ(all->steps_note, "") << "every snapshot embedded";
  EXPECT_EQ(all->step_label, "t = 2 s (step 20)") << "the view opens at the last";
  const nlohmann::json j = nlohmann::json::parse(all->data_json);
  ASSERT_EQ(j["snapshots"].size(), 11u);
  EXPECT_EQ(j["meshes"].size(), 1u) << "the body mesh is the same at every step: embedded once";
  EXPECT_EQ(j["snapshots"][0]["step"], 1);
  EXPECT_EQ(j["snapshots"][0]["wake"]["panels"], 8);
  EXPECT_EQ(j["snapshots"][10]["wake"]["panels"], 160);
  EXPECT_NE(j["snapshots"][0]["body"]["colours"], j["snapshots"][10]["body"]["colours"]) << "Cp changes over the run";

  View3DOptions few;
  few.max_snapshots = 4;
  const std::optional<View3D> four = make_run_view3d(run.snapshots, few, warnings);
  ASSERT_TRUE(four.has_value());
  EXPECT_EQ(four->snapshots, 4);
  const nlohmann::json k = nlohmann::json::parse(four->data_json);
  std::vector<int> steps;
  for (const nlohmann::json& e : k["snapshots"]) steps.push_back(e["step"].get<int>());
  EXPECT_EQ(steps, (std::vector<int>{1, 6, 14, 20})) << "evenly spaced over the 11, first and last";
  EXPECT_EQ(four->steps_note.rfind("4 of the run's 11 snapshots, evenly spaced", 0), 0u) << four->steps_note;
  EXPECT_EQ(four->ticks.front().label, all->ticks.front().label) << "one colour range: the run's, not the subsample's";

  // The byte budget takes fewer snapshots still: about as many as it holds of the largest.
  View3DOptions tight;
  tight.max_bytes = 60'000;
  const std::optional<View3D> budget = make_run_view3d(run.snapshots, tight, warnings);
  ASSERT_TRUE(budget.has_value());
  EXPECT_GE(budget->snapshots, 2);
  EXPECT_LT(budget->snapshots, 11);
  EXPECT_LE(budget->data_json.size(), tight.max_bytes) << "the budget holds (its estimate: the largest snapshot)";
  EXPECT_NE(budget->steps_note.find("at most 24 snapshots and 60 kB"), std::string::npos) << budget->steps_note;
}

// --- layering ----------------------------------------------------------------------------------

TEST(ReportLayering, MustacheInOneFileAndNoPrinting) {
  // architecture.md R4 (the template engine in one translation unit) and "no printing inside
  // report/" (the app prints); check_layering.cmake covers the include rules between modules.
  std::vector<std::string> mustache;
  for (const fs::directory_entry& e : fs::directory_iterator(std::string(UPANEL_SOURCE_DIR) + "/report")) {
    std::ifstream in(e.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("#include") != std::string::npos && line.find("kainjow") != std::string::npos)
        mustache.push_back(e.path().filename().string());
      for (const char* printing : {"printf(", "std::cout", "std::cerr", "puts(", "std::clog"})
        EXPECT_EQ(line.find(printing), std::string::npos) << e.path() << ": " << line;
    }
  }
  EXPECT_EQ(mustache, (std::vector<std::string>{"html.cpp"}));
}

TEST(ReportPng, FixtureFramesArePngs) {
  const std::string png = testing::encode_png(2, 1, {255, 0, 0, 0, 0, 255});
  EXPECT_EQ(png.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_NE(png.find("IHDR"), std::string::npos);
  EXPECT_NE(png.find("IEND"), std::string::npos);
}

}  // namespace
}  // namespace upanel::report
