// Render module without GL: colour maps, ranges, cameras and framing, meshes, ticks, image diff.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <utility>

#include "fixtures.hpp"
#include "render/camera.hpp"
#include "render/colour_map.hpp"
#include "render/errors.hpp"
#include "render/image_diff.hpp"
#include "render/overlay.hpp"
#include "render/scene.hpp"

namespace upanel::render {
namespace {

// Colour-map tables are stored as 8-bit values: exact to within one level.
constexpr float kColourTolerance = 1.0f / 255.0f + 1e-6f;
// Matrices are built in double precision from unit-scale inputs.
constexpr double kMatrixTolerance = 1e-12;
// A corner on the framing limit projects to |ndc| = 1 − margin up to rounding.
constexpr double kFramingTolerance = 1e-9;

Eigen::Vector3d project(const Camera& cam, double aspect, const Eigen::Vector3d& p) {
  const Eigen::Vector4d clip = cam.projection_matrix(aspect) * cam.view_matrix() * p.homogeneous();
  return clip.head<3>() / clip.w();
}

TEST(ColourMap, EndpointsMatchPublishedTables) {
  const Eigen::Vector3f low = map_colour(ColourMap::Coolwarm, 0.0);
  const Eigen::Vector3f high = map_colour(ColourMap::Coolwarm, 1.0);
  EXPECT_NEAR(low.x(), 59.0f / 255.0f, kColourTolerance);
  EXPECT_NEAR(low.z(), 192.0f / 255.0f, kColourTolerance);
  EXPECT_NEAR(high.x(), 180.0f / 255.0f, kColourTolerance);
  EXPECT_NEAR(map_colour(ColourMap::Viridis, 1.0).y(), 231.0f / 255.0f, kColourTolerance);
  // Clamped outside [0, 1]; non-finite gives the low end.
  EXPECT_EQ(map_colour(ColourMap::Turbo, -3.0), map_colour(ColourMap::Turbo, 0.0));
  EXPECT_EQ(map_colour(ColourMap::Viridis, std::nan("")), map_colour(ColourMap::Viridis, 0.0));
  for (ColourMap m : {ColourMap::Coolwarm, ColourMap::Viridis, ColourMap::Turbo, ColourMap::Grey})
    EXPECT_EQ(colour_map_from_string(to_string(m)), m);
  EXPECT_THROW((void)colour_map_from_string("jet"), RenderOptionError);
}

TEST(FieldRange, IncludeNormaliseWiden) {
  FieldRange r;
  EXPECT_TRUE(r.empty());
  r.include(std::nan(""));
  EXPECT_TRUE(r.empty());
  r.include(2.0);
  r.include(-2.0);
  EXPECT_DOUBLE_EQ(r.normalise(0.0), 0.5);
  EXPECT_DOUBLE_EQ(r.normalise(5.0), 1.0);
  const FieldRange point{1.0, 1.0};
  EXPECT_LT(point.widened().min, point.widened().max);
  EXPECT_DOUBLE_EQ(FieldRange{}.widened().max, 1.0);
}

TEST(FieldRange, ParseRange) {
  const FieldRange r = parse_range("-2.5:1", "--range");
  EXPECT_DOUBLE_EQ(r.min, -2.5);
  EXPECT_DOUBLE_EQ(r.max, 1.0);
  for (const char* bad : {"", "1", "1:", ":1", "2:1", "a:b", "1:1", "1:inf"})
    EXPECT_THROW((void)parse_range(bad, "--range"), RenderOptionError) << bad;
  try {
    (void)parse_range("3:1", "--range");
  } catch (const RenderOptionError& e) {
    EXPECT_NE(std::string(e.what()).find("--range"), std::string::npos) << e.what();
  }
}

TEST(Camera, ViewMatrixLooksAtTarget) {
  Camera cam;
  cam.eye = Eigen::Vector3d(3, -4, 2);
  cam.target = Eigen::Vector3d(1, 1, 0);
  cam.up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector4d t = cam.view_matrix() * cam.target.homogeneous();
  EXPECT_NEAR(t.x(), 0.0, kMatrixTolerance);
  EXPECT_NEAR(t.y(), 0.0, kMatrixTolerance);
  EXPECT_NEAR(t.z(), -(cam.eye - cam.target).norm(), kMatrixTolerance);
  // Up stays up on screen.
  const Eigen::Vector4d above = cam.view_matrix() * (cam.target + Eigen::Vector3d::UnitZ()).homogeneous();
  EXPECT_GT(above.y(), 0.0);
}

TEST(Camera, AutomaticFramingFitsEveryCornerTightly) {
  Bounds box;
  box.include(Eigen::Vector3d(-1, -3, -0.2));
  box.include(Eigen::Vector3d(4, 3, 0.5));
  const double aspect = 16.0 / 9.0;
  for (CameraPreset preset : {CameraPreset::Iso, CameraPreset::Top, CameraPreset::Side, CameraPreset::Front}) {
    CameraOptions options;
    options.preset = preset;
    Camera cam = frame_camera(options, box, aspect);
    cam.fit_clip_planes(box);
    double widest = 0.0;
    for (const Eigen::Vector3d& c : box.corners()) {
      const Eigen::Vector3d ndc = project(cam, aspect, c);
      EXPECT_LE(std::abs(ndc.x()), 1.0 - options.margin + kFramingTolerance) << to_string(preset);
      EXPECT_LE(std::abs(ndc.y()), 1.0 - options.margin + kFramingTolerance) << to_string(preset);
      EXPECT_GT(ndc.z(), -1.0) << "in front of the near plane";
      EXPECT_LT(ndc.z(), 1.0) << "before the far plane";
      widest = std::max({widest, std::abs(ndc.x()), std::abs(ndc.y())});
    }
    // Tight: some corner touches the margin.
    EXPECT_NEAR(widest, 1.0 - options.margin, 1e-6) << to_string(preset);
  }
}

TEST(Camera, OrbitKeepsDistanceAndFollowShifts) {
  Bounds box;
  box.include(Eigen::Vector3d(-1, -1, -1));
  box.include(Eigen::Vector3d(1, 1, 1));
  CameraOptions options;
  options.orbit_deg = 360.0;
  const Camera a = frame_camera(options, box, 1.5, 0.0);
  const Camera b = frame_camera(options, box, 1.5, 90.0);
  EXPECT_NEAR((a.eye - a.target).norm(), (b.eye - b.target).norm(), kMatrixTolerance);
  EXPECT_GT((a.eye - b.eye).norm(), 0.1);
  EXPECT_NEAR(a.eye.z(), b.eye.z(), kMatrixTolerance) << "orbits about the vertical";
  const Camera c = frame_camera(options, box, 1.5, 0.0, Eigen::Vector3d(10, 0, 0));
  EXPECT_NEAR((c.eye - a.eye - Eigen::Vector3d(10, 0, 0)).norm(), 0.0, kMatrixTolerance);
}

TEST(Camera, ExplicitCameraAndErrors) {
  CameraOptions options;
  options.eye = Eigen::Vector3d(0, -10, 0);
  options.target = Eigen::Vector3d(0, 0, 0);
  const Camera cam = frame_camera(options, Bounds{}, 1.0);
  EXPECT_EQ(cam.eye, *options.eye);
  options.up = Eigen::Vector3d(0, 1, 0);  // parallel to the view direction
  EXPECT_THROW((void)frame_camera(options, Bounds{}, 1.0), RenderOptionError);
  CameraOptions bad_fov;
  bad_fov.fov_deg = 0.0;
  EXPECT_THROW((void)frame_camera(bad_fov, Bounds{}, 1.0), RenderOptionError);
  EXPECT_THROW((void)camera_preset_from_string("above"), RenderOptionError);
}

TEST(Scene, FieldsBoundsAndValidation) {
  const snapshot::Snapshot s = fixtures::sphere(8, 12, 2.0);
  const FieldRange cp = field_range(s, Field::Cp, snapshot::PanelKind::Body);
  EXPECT_GT(cp.max, 0.5);   // near the stagnation points
  EXPECT_LT(cp.min, -1.0);  // near the equator
  EXPECT_TRUE(field_range(s, Field::Mu, snapshot::PanelKind::Wake).empty());
  const Bounds b = panel_bounds(s, snapshot::PanelKind::Body);
  EXPECT_NEAR(b.max.z(), 2.0, kMatrixTolerance);
  EXPECT_NEAR(body_reference_point(s, 0).norm(), 0.0, 1e-9);
  EXPECT_THROW((void)body_reference_point(s, 3), RenderOptionError);
  snapshot::Snapshot broken = s;
  broken.faces(0, 1) = 100000;
  EXPECT_THROW(validate_snapshot(broken), RenderError);
  snapshot::Snapshot short_cp = s;
  short_cp.cp.resize(3);
  EXPECT_THROW((void)field_values(short_cp, Field::Cp), RenderError);
  EXPECT_EQ(field_from_string("velocity"), Field::VelocityMagnitude);
  EXPECT_THROW((void)field_from_string("cq"), RenderOptionError);
}

TEST(Scene, AutomaticRangeLeavesOutSingularPanels) {
  // The sphere's analytic Cp over its area, then two neighbouring panels made singular.
  snapshot::Snapshot s = fixtures::sphere(16, 24);
  const FieldRange clean = automatic_range(s, Field::Cp, snapshot::PanelKind::Body);
  const FieldRange all = field_range(s, Field::Cp, snapshot::PanelKind::Body);
  EXPECT_DOUBLE_EQ(clean.min, all.min) << "nothing singular: the whole range";
  EXPECT_DOUBLE_EQ(clean.max, all.max);
  double area = 0.0;
  for (const WeightedValue& v : field_samples(s, Field::Cp, snapshot::PanelKind::Body)) area += v.weight;
  // Flat panels inscribed in the unit sphere: a little less than 4 pi.
  EXPECT_NEAR(area, 4.0 * 3.14159265358979, 0.03 * 4.0 * 3.14159265358979) << "the samples weigh the panels' areas";
  s.cp(40) = s.cp(41) = -40.2;
  const FieldRange robust = automatic_range(s, Field::Cp, snapshot::PanelKind::Body);
  EXPECT_GT(robust.min, -1.3) << "[" << robust.min << ", " << robust.max << "]";
  EXPECT_DOUBLE_EQ(automatic_range(s, Field::Cp, snapshot::PanelKind::Body, ColourRangeRule{0.0, 0.0}).min, -40.2);
  EXPECT_TRUE(automatic_range(s, Field::Mu, snapshot::PanelKind::Wake).empty());
}

TEST(Scene, MeshSplitsQuadsAndSortsFarToNear) {
  fixtures::WingFixture wf;
  wf.chordwise_panels = 4;
  wf.spanwise_panels = 4;
  wf.wake_rows = 5;
  const snapshot::Snapshot s = fixtures::wing(wf);
  int triangles = 0;
  int quads = 0;
  for (int f = 0; f < s.num_faces(); ++f)
    if (s.kind(f) == 0) (s.faces(f, 3) < 0 ? triangles : quads)++;
  ASSERT_GT(triangles, 0);
  ASSERT_GT(quads, 0);
  MeshStyle style;
  style.values = s.cp;
  style.range = field_range(s, Field::Cp, snapshot::PanelKind::Body);
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::nan(""));
  const TriangleMesh body =
      build_mesh(s, snapshot::PanelKind::Body, style, Eigen::Vector3d::Zero(), nan, Eigen::Vector3d::UnitX());
  EXPECT_EQ(body.vertex_count(), 3 * triangles + 6 * quads);

  style.values = s.mu;
  const Eigen::Vector3d eye(-20, 0, 0);
  const TriangleMesh wake =
      build_mesh(s, snapshot::PanelKind::Wake, style, Eigen::Vector3d::Zero(), eye, Eigen::Vector3d::UnitX());
  ASSERT_GT(wake.vertex_count(), 12);
  // Far to near along +x from an eye upstream: the first panel lies further downstream than the last.
  const float first_x = wake.data[0];
  const float last_x = wake.data[static_cast<std::size_t>(wake.vertex_count() - 1) * kFloatsPerVertex];
  EXPECT_GT(first_x, last_x);
  // Hidden diagonal: the vertex opposite it carries edge coordinate 1 in that slot everywhere.
  EXPECT_FLOAT_EQ(wake.data[10 + 1], 1.0f);
  EXPECT_FLOAT_EQ(wake.data[kFloatsPerVertex + 10 + 1], 1.0f);
  EXPECT_FLOAT_EQ(wake.data[2 * kFloatsPerVertex + 10 + 1], 1.0f);
}

TEST(Overlay, TicksAndLabels) {
  const std::vector<double> ticks = nice_ticks(FieldRange{-1.73, 0.98});
  ASSERT_FALSE(ticks.empty());
  for (double t : ticks) {
    EXPECT_GT(t, -1.73);
    EXPECT_LT(t, 0.98);
    EXPECT_NEAR(std::remainder(t, 0.5), 0.0, 1e-12) << t;
  }
  EXPECT_EQ(format_tick(0.0, FieldRange{-1.73, 0.98}), "0.0");
  EXPECT_EQ(format_tick(-1e-17, FieldRange{-1.73, 0.98}), "0.0") << "no negative zero";
  EXPECT_EQ(format_tick(0.1234, FieldRange{0.1, 0.2}), "0.123");
  EXPECT_EQ(format_tick(2.5e-5, FieldRange{0.0, 5e-5}), "2.5e-05");
}

/// Bounding rows [first, last] of the pixels where a and b differ; {-1, -1} when none do.
std::pair<int, int> differing_rows(const Image& a, const Image& b) {
  std::pair<int, int> rows{-1, -1};
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (std::memcmp(a.pixels.data() + (static_cast<std::size_t>(y) * a.width + x) * 3,
                      b.pixels.data() + (static_cast<std::size_t>(y) * b.width + x) * 3, 3) != 0) {
        if (rows.first < 0) rows.first = y;
        rows.second = y;
      }
  return rows;
}

TEST(Overlay, ClippedEndsWriteTheExtremeAtTheirTips) {
  EXPECT_EQ(format_extreme("min", -40.16872524914412), "min -40.2");
  EXPECT_EQ(format_extreme("max", 0.98476993), "max 0.985");
  EXPECT_EQ(format_extreme("min", -0.0), "min 0");
  // One Cp bar, 320 x 240 (the golden size): the pointed end alone, then with its extreme. The
  // long title sets the block's width, so the text does not move the bar.
  ColourBar bar{"Cp on the body panels", "", FieldRange{-1.62, 0.915}, ColourMap::Coolwarm, 0.0, true, false};
  const auto draw = [](const ColourBar& b) {
    Image image(320, 240, 255, 255, 255);
    draw_overlay(image, {b}, {}, false);
    return image;
  };
  const Image pointed = draw(bar);
  bar.lowest = -40.2;
  const Image low = draw(bar);
  const std::pair<int, int> low_rows = differing_rows(pointed, low);
  ASSERT_GE(low_rows.first, 0) << "'min -40.2' is written";
  bar.lowest = std::nan("");
  bar.extends_low = false;
  bar.extends_high = true;
  const Image pointed_high = draw(bar);
  bar.highest = 0.985;
  const std::pair<int, int> high_rows = differing_rows(pointed_high, draw(bar));
  ASSERT_GE(high_rows.first, 0) << "'max 0.985' is written";
  EXPECT_GT(low_rows.first, high_rows.second) << "the low end's text below the high end's";
  // A bar without pointed ends writes no extreme, whatever it is given.
  bar.extends_high = false;
  const Image plain = draw(bar);
  bar.lowest = -40.2;
  EXPECT_TRUE(plain == draw(bar));
}

TEST(Overlay, BarsStayInTheirStripAndTheSceneStopsAtIt) {
  const std::vector<ColourBar> bars = {
      ColourBar{"Cp", "", FieldRange{-1.62, 0.915}, ColourMap::Coolwarm, 0.0, true, true, -40.2, 0.985},
      ColourBar{"wake mu", "m^2/s", FieldRange{1.13, 6.9}, ColourMap::Viridis}};
  for (const auto& [width, height] :
       {std::pair{320, 240}, std::pair{640, 360}, std::pair{1280, 720}, std::pair{1920, 1080}}) {
    const int strip_left = width - colour_bar_strip_width(width, height);
    const std::vector<PixelBox> boxes = colour_bar_boxes(width, height, bars);
    ASSERT_EQ(boxes.size(), bars.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      EXPECT_GE(boxes[i].x0, strip_left) << width << "x" << height << " bar " << i << " fits in the strip";
      EXPECT_LE(boxes[i].x1, width);
      EXPECT_GE(boxes[i].y0, 0);
      EXPECT_LE(boxes[i].y1, height);
      if (i > 0) {
        EXPECT_GT(boxes[i].y0, boxes[i - 1].y1) << "blocks do not overlap";
      }
    }
    EXPECT_EQ(scene_width(width, height, bars), strip_left) << width << "x" << height;
    // What draw_overlay changes lies inside the boxes.
    Image blank(width, height, 40, 90, 140);
    Image drawn = blank;
    draw_overlay(drawn, bars, {}, false);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        if (std::memcmp(blank.at(x, y), drawn.at(x, y), 3) == 0) continue;
        bool inside = false;
        for (const PixelBox& b : boxes) inside |= x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1;
        ASSERT_TRUE(inside) << width << "x" << height << ": pixel (" << x << ", " << y << ") outside every box";
      }
  }
  EXPECT_EQ(scene_width(1280, 720, {}), 1280) << "no bars, no strip";
  // A bar wider than the strip (a long title) pushes the scene's edge left of its box.
  const std::vector<ColourBar> wide = {ColourBar{"Cp on the body panels of both wings", "", FieldRange{-1.0, 1.0}}};
  const PixelBox box = colour_bar_boxes(320, 240, wide).front();
  EXPECT_LT(box.x0, 320 - colour_bar_strip_width(320, 240));
  EXPECT_EQ(scene_width(320, 240, wide), box.x0);
}

TEST(ImageDiff, ThresholdFractionRmsAndSize) {
  Image a(40, 30, 200, 100, 50);
  Image b = a;
  DiffResult same = compare_images(a, b);
  EXPECT_FALSE(same.differ);
  EXPECT_EQ(same.max_difference, 0);
  b.at(5, 5)[1] = 110;  // one pixel, +10 in green
  const DiffResult strict = compare_images(a, b);
  EXPECT_TRUE(strict.differ);
  EXPECT_EQ(strict.differing_pixels, 1);
  EXPECT_EQ(strict.max_difference, 10);
  EXPECT_NEAR(strict.rms, std::sqrt(100.0 / (40 * 30 * 3)), 1e-12);
  EXPECT_FALSE(compare_images(a, b, DiffTolerance{10, 0.0, -1.0}).differ) << "within the threshold";
  EXPECT_FALSE(compare_images(a, b, DiffTolerance{0, 0.001, -1.0}).differ) << "within the fraction";
  EXPECT_TRUE(compare_images(a, b, DiffTolerance{10, 0.0, 0.1}).differ) << "over the RMS limit";
  EXPECT_TRUE(compare_images(a, Image(41, 30)).differ);
  const Image d = difference_image(a, b, 0);
  EXPECT_EQ(d.at(5, 5)[0], 255);
  EXPECT_EQ(d.at(5, 5)[1], 0);
  EXPECT_LT(d.at(0, 0)[0], 128) << "unchanged pixels are dimmed";
  EXPECT_NE(strict.summary().find("DIFFERENT"), std::string::npos);
}

}  // namespace
}  // namespace upanel::render
