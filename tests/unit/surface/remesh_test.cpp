// Unit tests of the CGAL mesh module: surface import and its errors, remeshing, quality, locator.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/errors.hpp"
#include "solver/geometry/mesh.hpp"
#include "solver/geometry/revolution.hpp"
#include "solver/surface/surface.hpp"

namespace upanel {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Remeshed vertices are projected onto the input surface, so the new surface is a chord
/// surface of the input: area and volume shrink by O(h^2 / R^2); the budget is 1 %.
constexpr double kRemeshRelTol = 0.01;
/// A target triangle count is met to within 5 % (RemeshOptions::panel_tolerance default) plus a
/// little slack for the last remeshing pass not being re-checked.
constexpr double kCountRelTol = 0.06;
/// Isotropic remeshing yields near-equilateral triangles; CGAL's passes leave a few poorer ones,
/// 15 deg is far above what would hurt the panel kernels (slivers of < 1 deg).
constexpr double kMinAngleDeg = 15.0;
/// Cube coordinates in the test files are small integers: exact in float (binary STL).
constexpr double kCubeTol = 1e-12;

const std::string kMeshDir = std::string(UPANEL_SOURCE_DIR) + "/tests/data/meshes/";

::testing::AssertionResult close(const std::string& what, double expected, double actual, double tolerance) {
  const double error = std::abs(actual - expected);
  std::printf("  %-40s expected %.10g actual %.10g error %.3g tolerance %.3g\n", what.c_str(), expected, actual, error,
              tolerance);
  if (error <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream s;
  s.precision(12);
  s << what << ": expected " << expected << ", actual " << actual << ", error " << error << ", tolerance " << tolerance;
  return ::testing::AssertionFailure() << s.str();
}

geometry::PanelMesh uv_sphere(double radius, int axial, int azimuthal) {
  geometry::RevolutionSpec spec;
  spec.name = "sphere";
  spec.profile = geometry::sphere_profile(radius);
  spec.axial_panels = axial;
  spec.azimuthal_panels = azimuthal;
  spec.axial_spacing = geometry::Spacing::Uniform;
  geometry::PanelMesh m = geometry::make_revolution(spec);
  // Centre the sphere at the origin (the generator puts the nose at x = 0).
  geometry::transform_mesh(m, Eigen::Matrix3d::Identity(), Eigen::Vector3d(-radius, 0.0, 0.0));
  return m;
}

void expect_valid(const geometry::PanelMesh& m, const std::string& what) {
  const geometry::MeshCheckReport r = geometry::check_mesh(m);
  std::string problems;
  for (const std::string& p : r.problems) problems += p + "; ";
  EXPECT_TRUE(r.ok()) << what << ": " << problems;
  EXPECT_GT(r.volume, 0.0) << what << " is not outward";
  for (int f = 0; f < m.num_faces(); ++f)
    ASSERT_TRUE(m.is_triangle(f)) << what << ": face " << f << " is not a triangle";
}

void print_quality(const char* what, const surface::MeshQuality& q) {
  std::printf("  %s: %d panels, area %.6g, volume %.6g, area ratio %.3g, max aspect %.3g, min angle %.2f deg\n", what,
              q.panels, q.area, q.volume, q.area_ratio, q.max_aspect_ratio, q.min_angle_deg);
}

// ---------------------------------------------------------------------------------------------
// remeshing

/// Remeshing a UV sphere (40 x 48 panels, itself 0.4 % short of the exact volume) to N
/// triangles: plain (vertices on the input surface) and volume-preserving.
class SphereRemesh : public ::testing::TestWithParam<int> {};

TEST_P(SphereRemesh, KeepsAreaVolumeAndClosure) {
  const double radius = 1.0;
  const geometry::PanelMesh input = uv_sphere(radius, 40, 48);
  const surface::MeshQuality qin = surface::mesh_quality(input);
  const double exact_area = 4.0 * kPi * radius * radius, exact_volume = 4.0 / 3.0 * kPi * std::pow(radius, 3);
  print_quality("input   ", qin);
  for (const bool preserve : {false, true}) {
    SCOPED_TRACE(preserve ? "preserve_volume" : "plain");
    surface::RemeshOptions options;
    options.target_panels = GetParam();
    options.preserve_volume = preserve;
    const auto t0 = std::chrono::steady_clock::now();
    const geometry::PanelMesh out = surface::remesh_surface(input, options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const surface::MeshQuality q = surface::mesh_quality(out);
    print_quality(preserve ? "preserve" : "plain   ", q);
    std::printf("  remeshing took %.3f s\n", seconds);
    expect_valid(out, "remeshed sphere");
    EXPECT_TRUE(close("panel count", options.target_panels, q.panels, kCountRelTol * options.target_panels));
    // Plain: flat triangles of edge L inscribed in a sphere of radius R lose volume
    // ~ L^2 / (2 R^2) (plane depth rc^2 / 2R, circumradius rc = L / sqrt 3, three times that
    // in volume); the 1 % budget holds where that bound is below it.
    const double chord_volume = q.mean_edge * q.mean_edge / (2.0 * radius * radius);
    const double volume_tol = preserve ? kRemeshRelTol : std::max(kRemeshRelTol, chord_volume);
    EXPECT_TRUE(close("area vs input", qin.area, q.area, kRemeshRelTol * qin.area));
    EXPECT_TRUE(close("volume vs input", qin.volume, q.volume, volume_tol * qin.volume));
    std::printf("  vs exact sphere: area error %.3f %%, volume error %.3f %% (input: %.3f %%, %.3f %%)\n",
                100.0 * (q.area - exact_area) / exact_area, 100.0 * (q.volume - exact_volume) / exact_volume,
                100.0 * (qin.area - exact_area) / exact_area, 100.0 * (qin.volume - exact_volume) / exact_volume);
    EXPECT_GT(q.min_angle_deg, kMinAngleDeg);
    if (!preserve) {
      // Every vertex lies on the input surface, hence within the input's chord error of the sphere.
      const double chord = radius * (1.0 - std::cos(kPi / 40.0));
      for (int i = 0; i < out.num_vertices(); ++i) {
        const double r = out.vertices.row(i).norm();
        ASSERT_LE(std::abs(r - radius), chord + 1e-9) << "vertex " << i << " off the sphere";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Counts, SphereRemesh, ::testing::Values(1000, 3000));

TEST(Remesh, TargetEdgeLengthGivesThatMeanEdge) {
  const geometry::PanelMesh input = uv_sphere(1.0, 30, 36);
  surface::RemeshOptions options;
  options.target_edge = 0.1;
  const surface::MeshQuality q = surface::mesh_quality(surface::remesh_surface(input, options));
  print_quality("output", q);
  // CGAL splits above 4/3 and collapses below 4/5 of the target: the mean lies in between.
  EXPECT_GT(q.mean_edge, 0.8 * options.target_edge);
  EXPECT_LT(q.mean_edge, 4.0 / 3.0 * options.target_edge);
}

geometry::PanelMesh fuselage() {
  geometry::RevolutionSpec spec;
  spec.name = "fuselage";
  spec.profile = geometry::fuselage_profile(10.0, 0.6, 0.2, 0.35);
  spec.axial_panels = 60;
  spec.azimuthal_panels = 32;
  return geometry::make_revolution(spec);
}

int count_in_box(const geometry::PanelMesh& m, const surface::RefineBox& b) {
  int n = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    const int k = m.is_triangle(f) ? 3 : 4;
    for (int j = 0; j < k; ++j) c += m.vertices.row(m.faces(f, j)).transpose() / k;
    if ((c.array() >= b.lo.array()).all() && (c.array() <= b.hi.array()).all()) ++n;
  }
  return n;
}

TEST(Remesh, FuselageKeepsShapeAndRefineBoxAddsPanels) {
  const geometry::PanelMesh input = fuselage();
  const surface::MeshQuality qin = surface::mesh_quality(input);
  print_quality("input   ", qin);
  surface::RemeshOptions options;
  options.target_panels = 490;

  // Plain: every vertex on the input surface (the locator's distance), volume below the input's.
  const geometry::PanelMesh plain = surface::remesh_surface(input, options);
  const surface::MeshQuality qp = surface::mesh_quality(plain);
  print_quality("plain   ", qp);
  expect_valid(plain, "remeshed fuselage");
  EXPECT_TRUE(close("panel count", 490, qp.panels, kCountRelTol * 490));
  surface::SurfaceLocator on_input;
  on_input.build(input.vertices, input.faces);
  // Projection is done in double precision onto the input triangles: round-off of O(10 m).
  constexpr double kOnSurfaceTol = 1e-9;
  double max_off = 0.0;
  for (int i = 0; i < plain.num_vertices(); ++i)
    max_off = std::max(max_off, on_input.nearest(plain.vertices.row(i).transpose()).distance);
  EXPECT_TRUE(close("max vertex distance to input surface", 0.0, max_off, kOnSurfaceTol));
  std::printf("  plain: area %.2f %%, volume %.2f %% vs input (chord loss of ~%d edges around)\n",
              100.0 * (qp.area - qin.area) / qin.area, 100.0 * (qp.volume - qin.volume) / qin.volume,
              static_cast<int>(2.0 * kPi * 0.6 / qp.mean_edge));
  EXPECT_LT(qp.volume, qin.volume);

  // Volume-preserving: within 1 % in area and volume.
  options.preserve_volume = true;
  const geometry::PanelMesh out = surface::remesh_surface(input, options);
  const surface::MeshQuality q = surface::mesh_quality(out);
  print_quality("preserve", q);
  expect_valid(out, "volume-preserving remeshed fuselage");
  EXPECT_TRUE(close("panel count", 490, q.panels, kCountRelTol * 490));
  EXPECT_TRUE(close("area vs input", qin.area, q.area, kRemeshRelTol * qin.area));
  EXPECT_TRUE(close("volume vs input", qin.volume, q.volume, kRemeshRelTol * qin.volume));
  EXPECT_GT(q.min_angle_deg, kMinAngleDeg);

  // Refine the nose: edge halved there -> about 4x the panels per area inside the box.
  surface::RemeshOptions uniform;
  uniform.target_edge = q.mean_edge;
  surface::RemeshOptions refined = uniform;
  surface::RefineBox box;
  box.lo = Eigen::Vector3d(-0.1, -1.0, -1.0);
  box.hi = Eigen::Vector3d(2.0, 1.0, 1.0);
  box.factor = 2.0;
  refined.refine.push_back(box);
  const geometry::PanelMesh before = surface::remesh_surface(input, uniform);
  const geometry::PanelMesh after = surface::remesh_surface(input, refined);
  expect_valid(after, "refined fuselage");
  const int n_before = count_in_box(before, box), n_after = count_in_box(after, box);
  std::printf("  triangles in nose box: %d before, %d after refinement (total %d -> %d)\n", n_before, n_after,
              before.num_faces(), after.num_faces());
  // factor 2 should give ~4x; 2.5x leaves room for the transition band and the clipped rim.
  constexpr double kMinDensityGain = 2.5;
  EXPECT_GT(n_after, kMinDensityGain * n_before);
  // Outside the box the density is unchanged but for the transition band next to the box
  // border (one or two rows of smaller triangles): 30 %.
  constexpr double kOutsideCountTol = 0.30;
  const int out_before = before.num_faces() - n_before, out_after = after.num_faces() - n_after;
  EXPECT_TRUE(close("triangles outside the box", out_before, out_after, kOutsideCountTol * out_before));
}

TEST(Remesh, RejectsBadOptions) {
  const geometry::PanelMesh input = uv_sphere(1.0, 8, 12);
  surface::RemeshOptions none;
  EXPECT_THROW((void)surface::remesh_surface(input, none), InputError);
  surface::RemeshOptions both;
  both.target_edge = 0.1;
  both.target_panels = 100;
  EXPECT_THROW((void)surface::remesh_surface(input, both), InputError);
  surface::RemeshOptions bad_box;
  bad_box.target_edge = 0.1;
  bad_box.refine.push_back({Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero(), 2.0});
  EXPECT_THROW((void)surface::remesh_surface(input, bad_box), InputError);
}

// ---------------------------------------------------------------------------------------------
// import

std::string error_of(const std::string& file, const surface::SurfaceImportOptions& options = {}) {
  try {
    (void)surface::import_surface(file, options);
  } catch (const InputError& e) {
    std::printf("  %s\n", e.what());
    return std::string("input: ") + e.what();
  } catch (const IoError& e) {
    std::printf("  %s\n", e.what());
    return std::string("io: ") + e.what();
  }
  return "no error";
}

class GoodCube : public ::testing::TestWithParam<const char*> {};

TEST_P(GoodCube, ImportsClosedOutwardUnitCube) {
  std::vector<std::string> notes;
  surface::SurfaceImportOptions options;
  options.scale = 2.0;
  const geometry::PanelMesh m = surface::import_surface(kMeshDir + GetParam(), options, &notes);
  EXPECT_TRUE(notes.empty());
  EXPECT_EQ(m.num_vertices(), 8);
  EXPECT_EQ(m.num_faces(), 12);
  expect_valid(m, GetParam());
  const surface::MeshQuality q = surface::mesh_quality(m);
  EXPECT_TRUE(close("area (scale 2)", 24.0, q.area, kCubeTol));
  EXPECT_TRUE(close("volume (scale 2)", 8.0, q.volume, kCubeTol));
}

INSTANTIATE_TEST_SUITE_P(Formats, GoodCube,
                         ::testing::Values("cube_ascii.stl", "cube_binary.stl", "cube.obj", "cube.off", "cube.ply",
                                           "cube_binary_be.ply", "cube_colour_normals.off"));

TEST(Import, InvertedCubeIsFlippedWithANote) {
  std::vector<std::string> notes;
  const geometry::PanelMesh m = surface::import_surface(kMeshDir + "inverted_cube.obj", {}, &notes);
  ASSERT_EQ(notes.size(), 1u);
  std::printf("  note: %s\n", notes[0].c_str());
  EXPECT_NE(notes[0].find("inverted_cube.obj"), std::string::npos);
  EXPECT_NE(notes[0].find("inside out"), std::string::npos);
  EXPECT_TRUE(close("volume after flip", 1.0, surface::mesh_quality(m).volume, kCubeTol));
  expect_valid(m, "flipped cube");
  surface::SurfaceImportOptions strict;
  strict.fix_orientation = false;
  const std::string e = error_of(kMeshDir + "inverted_cube.obj", strict);
  EXPECT_NE(e.find("inside out"), std::string::npos) << e;
}

struct BadFile {
  const char* file;
  const char* kind;  // "input" or "io"
  std::vector<const char*> mentions;
};

class BadImport : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadImport, NamesFileAndProblem) {
  const BadFile& c = GetParam();
  const std::string e = error_of(kMeshDir + c.file);
  EXPECT_EQ(e.rfind(std::string(c.kind) + ": ", 0), 0u) << e;
  EXPECT_NE(e.find(c.file), std::string::npos) << e;
  for (const char* m : c.mentions) EXPECT_NE(e.find(m), std::string::npos) << "missing '" << m << "' in: " << e;
}

INSTANTIATE_TEST_SUITE_P(
    Errors, BadImport,
    ::testing::Values(
        BadFile{"open_cube.obj", "input", {"not closed", "4 open", "edge ("}},
        BadFile{"nonmanifold_edge.obj", "input", {"1 non-manifold edge", "shared by 4 faces"}},
        BadFile{"nonmanifold_vertex.off", "input", {"non-manifold vertex", "face 4"}},
        BadFile{"self_intersecting.obj", "input", {"intersects itself", "faces "}},
        BadFile{"degenerate_face.off", "input", {"1 degenerate face", "face 12"}},
        BadFile{"garbled.off", "input", {"cannot parse as off"}},
        // Files CGAL 5.5's readers would trust (mesh_file_check.hpp): each message
        // names the line, the value and what was expected.
        BadFile{"huge_face.off", "input", {"line 7 (face 0)", "1000000000 corners", "expected 0 to 25"}},
        BadFile{"bad_index.off", "input", {"line 9 (face 2) corner 2", "vertex index 7", "expected 0 to 3"}},
        BadFile{"binary.off", "input", {"binary OFF is not supported", "text OFF"}},
        BadFile{"mixed_colours.off", "input", {"line 8 (vertex 5)", "3 colour numbers where the first has 0"}},
        BadFile{"list_coordinate.ply", "input", {"line 4", "'x' of type 'list float'", "expected float or double"}},
        BadFile{"no_end_header.ply", "input", {"line 9: '0'", "is the end_header line missing?"}},
        BadFile{"huge_list.ply", "input", {"line 13", "list 'vertex_indices' of 2000000000 values", "expected 0 to 3"}},
        BadFile{"empty.stl", "input", {"empty"}}, BadFile{"cube.xyz", "input", {"unknown surface format", ".stl"}},
        BadFile{"missing.stl", "io", {"no such file"}}),
    [](const ::testing::TestParamInfo<BadFile>& param_info) {
      std::string n = param_info.param.file;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

TEST(Import, RejectsBadScale) {
  surface::SurfaceImportOptions o;
  o.scale = -1.0;
  EXPECT_NE(error_of(kMeshDir + "cube.obj", o).find("scale"), std::string::npos);
}

TEST(WriteSurface, ObjRoundTripAndVtp) {
  const geometry::PanelMesh m = surface::import_surface(kMeshDir + "cube.off");
  const std::filesystem::path dir = std::filesystem::path(UPANEL_BINARY_DIR) / "remesh_test_out";
  std::filesystem::create_directories(dir);
  surface::write_surface(m, (dir / "cube.obj").string());
  const geometry::PanelMesh back = surface::import_surface((dir / "cube.obj").string());
  EXPECT_EQ(back.num_faces(), 12);
  EXPECT_TRUE(close("round-trip volume", 1.0, surface::mesh_quality(back).volume, kCubeTol));
  surface::write_surface(m, (dir / "cube.vtp").string());
  std::ifstream vtp(dir / "cube.vtp");
  std::stringstream s;
  s << vtp.rdbuf();
  EXPECT_NE(s.str().find("NumberOfPolys=\"12\""), std::string::npos);
  EXPECT_THROW(surface::write_surface(m, (dir / "cube.stl").string()), InputError);
  EXPECT_THROW(surface::write_surface(m, (dir / "no_such_dir" / "cube.obj").string()), IoError);
}

// ---------------------------------------------------------------------------------------------
// locator

TEST(SurfaceLocator, InsideOutsideAndNearestOnSphere) {
  const double radius = 1.0;
  const int axial = 24, azimuthal = 32;
  const geometry::PanelMesh sphere = uv_sphere(radius, axial, azimuthal);
  // Largest chord sag of the mesh: the flat panels lie up to R (1 - cos(dtheta / 2)) inside
  // the sphere (equator quads, angular size 2 pi / azimuthal by pi / axial; diagonal half-angle).
  const double dphi = 2.0 * kPi / azimuthal, dth = kPi / axial;
  const double kChordError = radius * (1.0 - std::cos(0.5 * std::hypot(dphi, dth)));
  surface::SurfaceLocator loc;
  EXPECT_TRUE(loc.empty());
  EXPECT_FALSE(loc.inside(Eigen::Vector3d::Zero()));
  const auto t0 = std::chrono::steady_clock::now();
  loc.build(sphere.vertices, sphere.faces);
  const double build_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  build over %d panels: %.3f ms\n", sphere.num_faces(), build_ms);
  ASSERT_FALSE(loc.empty());

  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  double max_dist_err = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d p(2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng));
    const double r = p.norm();
    // Points within the chord band are legitimately ambiguous (between mesh and sphere).
    if (std::abs(r - radius) <= kChordError) continue;
    ++checked;
    ASSERT_EQ(loc.inside(p), r < radius) << "point (" << p.transpose() << "), r = " << r;
    const surface::SurfaceLocator::Nearest n = loc.nearest(p);
    const double err = std::abs(n.distance - std::abs(r - radius));
    max_dist_err = std::max(max_dist_err, err);
    ASSERT_LE(err, kChordError) << "distance at r = " << r;
    ASSERT_NEAR(n.normal.norm(), 1.0, 1e-12);
    ASSERT_GE(n.face, 0);
    ASSERT_LT(n.face, sphere.num_faces());
    // Outward normal: points along the radius at the nearest point (within a panel's angle).
    ASSERT_GT(n.normal.dot(n.point.normalized()), std::cos(std::hypot(dphi, dth)));
  }
  std::printf("  %d points checked; max |distance - |r - R|| = %.3g (chord tolerance %.3g)\n", checked, max_dist_err,
              kChordError);
  // Points exactly at vertices and on faces are not inside.
  EXPECT_FALSE(loc.inside(sphere.vertices.row(5).transpose()));
  EXPECT_TRUE(loc.inside(Eigen::Vector3d(0.0, 0.0, 0.0)));
  EXPECT_TRUE(loc.inside(Eigen::Vector3d(0.0, 0.0, 0.9)));  // on the seam plane: degenerate rays retried
  EXPECT_FALSE(loc.inside(Eigen::Vector3d(1.5, 0.0, 0.0)));
}

TEST(SurfaceLocator, TwoBodiesAndMove) {
  geometry::PanelMesh a = uv_sphere(1.0, 12, 16);
  geometry::PanelMesh b = a;
  geometry::transform_mesh(b, Eigen::Matrix3d::Identity(), Eigen::Vector3d(5.0, 0.0, 0.0));
  geometry::append_mesh(a, b);
  surface::SurfaceLocator loc;
  loc.build(a.vertices, a.faces);
  EXPECT_TRUE(loc.inside(Eigen::Vector3d(0.0, 0.0, 0.0)));
  EXPECT_TRUE(loc.inside(Eigen::Vector3d(5.0, 0.2, 0.1)));
  EXPECT_FALSE(loc.inside(Eigen::Vector3d(2.5, 0.0, 0.0)));
  const surface::SurfaceLocator::Nearest n = loc.nearest(Eigen::Vector3d(7.0, 0.0, 0.0));
  EXPECT_GE(n.face, a.num_faces() / 2);
  surface::SurfaceLocator moved = std::move(loc);
  EXPECT_TRUE(moved.inside(Eigen::Vector3d(5.0, 0.0, 0.0)));
  EXPECT_THROW(loc.build(a.vertices, Eigen::MatrixX4i::Constant(1, 4, 100000)), InputError);
}

TEST(SurfaceLocator, ThroughputAndBuildTime) {
  const geometry::PanelMesh sphere = uv_sphere(1.0, 48, 64);  // ~3000 panels, ~6000 triangles
  surface::SurfaceLocator loc;
  auto t0 = std::chrono::steady_clock::now();
  loc.build(sphere.vertices, sphere.faces);
  const double build_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<Eigen::Vector3d> pts(40000);
  for (Eigen::Vector3d& p : pts) p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  // Queries are const and thread-safe: run them on kThreads std::threads at once (as an OpenMP
  // loop in the wake update would).
  constexpr int kThreads = 2;
  const auto run = [&](auto&& query) {
    std::vector<std::thread> threads;
    std::vector<double> partial(kThreads, 0.0);
    const auto start = std::chrono::steady_clock::now();
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        for (std::size_t i = static_cast<std::size_t>(t); i < pts.size(); i += kThreads)
          partial[static_cast<std::size_t>(t)] += query(pts[i]);
      });
    for (std::thread& th : threads) th.join();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::make_pair(partial[0] + partial[1], s);
  };
  const auto [inside, t_inside] = run([&](const Eigen::Vector3d& p) { return loc.inside(p) ? 1.0 : 0.0; });
  const auto [dsum, t_nearest] = run([&](const Eigen::Vector3d& p) { return loc.nearest(p).distance; });
  // Same answers as a single-threaded pass (no data race in the tree).
  double inside_serial = 0.0;
  const auto ts = std::chrono::steady_clock::now();
  for (const Eigen::Vector3d& p : pts) inside_serial += loc.inside(p) ? 1.0 : 0.0;
  const double t_serial = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
  EXPECT_EQ(inside, inside_serial);
  std::printf(
      "  %d panels: build %.2f ms; inside %.3g queries/s (%d threads), %.3g queries/s (1 thread); "
      "nearest %.3g queries/s (%d threads)\n",
      sphere.num_faces(), build_ms, pts.size() / t_inside, kThreads, pts.size() / t_serial, pts.size() / t_nearest,
      kThreads);
  // Wake-like points: within 0.1 R of the surface (the nearest query's typical use; points deep
  // inside a sphere are its worst case, every triangle being almost equally far).
  std::vector<Eigen::Vector3d> near_pts(pts.size());
  std::uniform_real_distribution<double> shell(0.9, 1.1);
  for (std::size_t i = 0; i < pts.size(); ++i) near_pts[i] = pts[i].normalized() * shell(rng);
  pts.swap(near_pts);
  const auto [dnear, t_near] = run([&](const Eigen::Vector3d& p) { return loc.nearest(p).distance; });
  const auto [inear, t_inear] = run([&](const Eigen::Vector3d& p) { return loc.inside(p) ? 1.0 : 0.0; });
  std::printf("  near-surface points: nearest %.3g queries/s, inside %.3g queries/s (%d threads)\n",
              pts.size() / t_near, pts.size() / t_inear, kThreads);
  EXPECT_GT(dnear, 0.0);
  EXPECT_GT(inear, 0.0);
  // Fraction inside ~ sphere / cube volume = (4/3 pi) / 27.
  const double frac = inside / static_cast<double>(pts.size());
  EXPECT_TRUE(close("inside fraction", 4.0 / 3.0 * kPi / 27.0, frac, 0.01));
  EXPECT_GT(dsum, 0.0);
}

}  // namespace
}  // namespace upanel
