// The default case's automatic Cp range shows the flow: within 10 % of the mid-span extremes,
// the same in the frames and in the report's 3-D view.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "render/colour_map.hpp"
#include "render/run_render.hpp"
#include "render/scene.hpp"
#include "report/format.hpp"
#include "report/view3d.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "support/capture.hpp"

namespace upanel {
namespace {

namespace fs = std::filesystem;

/// Each end of the automatic Cp range lies within this fraction of the magnitude of the
/// mid-span extreme it stands for: the colours then span the flow a reader looks at (the
/// suction peak and the stagnation line of the wing's middle), not its singular corners.
constexpr double kMidSpanRangeTolerance = 0.10;
/// Panels within this fraction of the span of the plane of symmetry make up "mid-span".
constexpr double kMidSpanFraction = 0.10;
/// The mid-span suction peak sits at the blue end of the colour map: its position on the map
/// (0 = the blue end, 0.5 = white) at most this.
constexpr double kSuctionPeakMaxPosition = 0.05;

struct Extremes {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
};

/// Lowest and highest Cp of the body panels whose centroid lies within kMidSpanFraction of the
/// span of y = 0.
Extremes mid_span_extremes(const snapshot::Snapshot& s) {
  double y_lo = std::numeric_limits<double>::infinity();
  double y_hi = -y_lo;
  for (int f = 0; f < s.num_faces(); ++f) {
    if (s.kind(f) != static_cast<int>(snapshot::PanelKind::Body)) continue;
    for (int i = 0; i < (s.faces(f, 3) < 0 ? 3 : 4); ++i) {
      y_lo = std::min(y_lo, s.vertices(s.faces(f, i), 1));
      y_hi = std::max(y_hi, s.vertices(s.faces(f, i), 1));
    }
  }
  Extremes e;
  for (int f = 0; f < s.num_faces(); ++f) {
    if (s.kind(f) != static_cast<int>(snapshot::PanelKind::Body)) continue;
    const int corners = s.faces(f, 3) < 0 ? 3 : 4;
    double y = 0.0;
    for (int i = 0; i < corners; ++i) y += s.vertices(s.faces(f, i), 1) / corners;
    if (std::abs(y) >= kMidSpanFraction * (y_hi - y_lo)) continue;
    e.min = std::min(e.min, s.cp(f));
    e.max = std::max(e.max, s.cp(f));
  }
  return e;
}

TEST(ColourRangeCase, WingSteadyRangeIsTheMidSpanFlowInFramesAndReport) {
  const case_file::CaseFile c =
      case_file::load_case(std::string(UPANEL_SOURCE_DIR) + "/cases/02_wing_steady/case.yaml");
  solver::Simulation sim(c.input);
  testing::Capture cap;
  ASSERT_EQ(sim.run({&cap}).status, snapshot::RunStatus::Completed);
  const snapshot::Snapshot& s = cap.snapshot;

  // The frames: the range render_run chooses over the run directory's snapshots.
  const fs::path dir = fs::path(UPANEL_BINARY_DIR) / "tests" / "colour_range_case";
  fs::remove_all(dir);
  {
    snapshot::RunInfo info;
    info.case_name = c.name;
    snapshot::RunDirectoryWriter writer(dir.string(), info, cap.names);
    writer.write_step(s, cap.loads);
    snapshot::RunSummary summary;
    summary.steps_completed = 1;
    writer.finish(summary);
  }
  render::AnimationOptions options;
  options.style.width = 320;
  options.style.height = 240;
  const render::AnimationResult rendered = render::render_run(dir.string(), options);
  const render::FieldRange range = rendered.body_range;

  const Extremes mid = mid_span_extremes(s);
  const render::FieldRange all = render::field_range(s, render::Field::Cp, snapshot::PanelKind::Body);
  const double low_error = std::abs(range.min - mid.min) / std::abs(mid.min);
  const double high_error = std::abs(range.max - mid.max) / std::abs(mid.max);
  std::printf(
      "02_wing_steady Cp: automatic range [%.4f, %.4f], mid-span (|y| < %.0f %% of the span) [%.4f, %.4f], all "
      "panels [%.4f, %.4f]\n  errors: low end %.2f %%, high end %.2f %%; tolerance kMidSpanRangeTolerance = %.0f %%\n",
      range.min, range.max, 100.0 * kMidSpanFraction, mid.min, mid.max, all.min, all.max, 100.0 * low_error,
      100.0 * high_error, 100.0 * kMidSpanRangeTolerance);
  EXPECT_LE(low_error, kMidSpanRangeTolerance) << "low end " << range.min << " against the suction peak " << mid.min;
  EXPECT_LE(high_error, kMidSpanRangeTolerance) << "high end " << range.max << " against " << mid.max;
  EXPECT_LT(all.min, range.min) << "the singular tip panels are left out";
  EXPECT_DOUBLE_EQ(rendered.body_values.min, all.min) << "and reported as clipped";
  const double peak = render::colour_position(mid.min, range.widened(), 0.0);
  std::printf("  suction peak at %.3f on the colour map (0 = blue end); at most kSuctionPeakMaxPosition = %.2f\n", peak,
              kSuctionPeakMaxPosition);
  EXPECT_LE(peak, kSuctionPeakMaxPosition);

  // The report's 3-D view: the same rule, so the same range, in its colour bar's end labels.
  ColourRangeSamples samples;
  report::add_cp_samples(samples, s);
  const std::optional<report::View3D> view = report::make_view3d(s, report::View3DOptions{}, samples.range());
  ASSERT_TRUE(view.has_value());
  EXPECT_EQ(view->ticks.front().label, "\u2264 " + report::format_significant(range.min, 3));
  EXPECT_EQ(view->ticks.back().label, "\u2265 " + report::format_significant(range.max, 3));
  EXPECT_NE(view->clip_note.find("(lowest " + report::format_significant(all.min, 3) + ")"), std::string::npos)
      << view->clip_note;
}

}  // namespace
}  // namespace upanel
