// Snapshot files and run directories: exact round trips, error messages, atomicity.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "common/errors.hpp"
#include "solver/snapshot/panel_samples.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/snapshot.hpp"
#include "solver/snapshot/tables.hpp"
#include "solver/snapshot/validation_file.hpp"
#include "solver/snapshot/vtp.hpp"

namespace upanel {
namespace {

namespace fs = std::filesystem;

/// A fresh, empty directory under the build tree for one test.
fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(UPANEL_BINARY_DIR) / "test_scratch" / "snapshot_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Names of every file below `dir`, relative, sorted.
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    names.insert(fs::relative(e.path(), dir).generic_string());
  return names;
}

/// Values that stress round-tripping: negative, tiny, denormal, huge, not exactly decimal.
const double kAwkward[] = {-1.0 / 3.0,    5e-324, 2.2250738585072014e-308, 1.7976931348623157e308,
                           -0.0,          0.1,    -123456.78901234567,     1e-300,
                           6.02214076e23, 0.0};

/// Two quads and a triangle on body 0 ("wing", two components), one quad on body 1
/// ("tail é", a non-ASCII name), two wake panels (a quad and a triangle) behind the wing.
snapshot::Snapshot mixed_snapshot() {
  snapshot::Snapshot s;
  s.step = 42;
  s.time = 0.1 * 3;  // 0.30000000000000004: needs all 17 digits
  s.vertices.resize(9, 3);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 3; ++j) s.vertices(i, j) = kAwkward[(i + j) % 10] + 0.25 * i - 0.5 * j;
  s.faces.resize(6, 4);
  s.faces << 0, 1, 2, 3,  //
      1, 4, 5, 2,         //
      3, 2, 6, -1,        //
      4, 7, 8, 5,         //
      6, 7, 8, 0,         //
      0, 4, 8, -1;
  s.kind.resize(6);
  s.kind << 0, 0, 0, 0, 1, 1;
  s.body_id.resize(6);
  s.body_id << 0, 0, 0, 1, 0, 0;
  s.component_id.resize(6);
  s.component_id << 0, 1, 1, 2, 0, 1;
  s.mu.resize(6);
  s.sigma.resize(6);
  s.cp.resize(6);
  s.velocity.resize(6, 3);
  for (int i = 0; i < 6; ++i) {
    s.mu(i) = kAwkward[i] * 3.0 + i;
    s.sigma(i) = s.kind(i) == 1 ? 0.0 : kAwkward[(i + 3) % 10];
    s.cp(i) = s.kind(i) == 1 ? 0.0 : 1.0 - kAwkward[(i + 5) % 10];
    for (int j = 0; j < 3; ++j) s.velocity(i, j) = s.kind(i) == 1 ? 0.0 : kAwkward[(i + 2 * j) % 10] - 7.0 * j;
  }
  s.body_names = {"wing", "tail é"};
  s.component_names = {"wing.main", "wing.flap", "tail é.fin"};
  return s;
}

/// Exact comparison, NaN equal to NaN, -0 distinct from +0 (the bits must survive).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

template <class Derived>
void expect_same(const Eigen::DenseBase<Derived>& expected, const Eigen::DenseBase<Derived>& actual, const char* name) {
  ASSERT_EQ(expected.rows(), actual.rows()) << name;
  ASSERT_EQ(expected.cols(), actual.cols()) << name;
  for (Eigen::Index i = 0; i < expected.rows(); ++i)
    for (Eigen::Index j = 0; j < expected.cols(); ++j) {
      if constexpr (std::is_floating_point_v<typename Derived::Scalar>) {
        EXPECT_TRUE(same_bits(expected(i, j), actual(i, j)))
            << name << "(" << i << "," << j << "): expected " << expected(i, j) << ", actual " << actual(i, j)
            << " (exact equality required)";
      } else {
        EXPECT_EQ(expected(i, j), actual(i, j)) << name << "(" << i << "," << j << ")";
      }
    }
}

void expect_same_snapshot(const snapshot::Snapshot& a, const snapshot::Snapshot& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_TRUE(same_bits(a.time, b.time)) << "time: expected " << a.time << ", actual " << b.time;
  expect_same(a.vertices, b.vertices, "vertices");
  expect_same(a.faces, b.faces, "faces");
  expect_same(a.kind, b.kind, "kind");
  expect_same(a.body_id, b.body_id, "body_id");
  expect_same(a.component_id, b.component_id, "component_id");
  expect_same(a.mu, b.mu, "mu");
  expect_same(a.sigma, b.sigma, "sigma");
  expect_same(a.cp, b.cp, "cp");
  expect_same(a.velocity, b.velocity, "velocity");
  EXPECT_EQ(a.body_names, b.body_names);
  EXPECT_EQ(a.component_names, b.component_names);
}

/// Asserts that `f` throws IoError whose message contains every one of `parts`.
template <class F>
void expect_io_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected IoError, nothing was thrown";
  } catch (const IoError& e) {
    const std::string what = e.what();
    for (const std::string& part : parts)
      EXPECT_NE(what.find(part), std::string::npos) << "message \"" << what << "\" lacks \"" << part << "\"";
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected IoError, got another exception: " << e.what();
  }
}

// ------------------------------------------------------------------------------------------

TEST(RunStatusText, RoundTripsAndRejectsUnknown) {
  for (snapshot::RunStatus s : {snapshot::RunStatus::Completed, snapshot::RunStatus::NumericalFailure,
                                snapshot::RunStatus::Interrupted, snapshot::RunStatus::Collision})
    EXPECT_EQ(snapshot::run_status_from_string(to_string(s)), s);
  EXPECT_EQ(to_string(snapshot::RunStatus::NumericalFailure), "numerical_failure");
  EXPECT_EQ(to_string(snapshot::RunStatus::Collision), "collision");
  EXPECT_THROW((void)snapshot::run_status_from_string("done"), std::invalid_argument);
}

TEST(PanelSamples, AreasOfQuadsTrianglesAndWarpedQuads) {
  snapshot::Snapshot s;
  s.vertices.resize(7, 3);
  s.vertices << 0, 0, 0, 2, 0, 0, 2, 3, 0, 0, 3, 0,  // a 2 x 3 rectangle
      1, 1, 1,                                       // the apex of a warped quad
      5, 5, 5, 9, 9, 9;                              //
  s.faces.resize(4, 4);
  s.faces << 0, 1, 2, 3,  //
      0, 1, 2, -1,        //
      0, 1, 4, 3,         // warped: its vector area is half the diagonals' cross product
      0, 1, 99, -1;       // a vertex out of range
  s.kind.resize(4);
  s.kind << 0, 0, 1, 0;
  s.cp.resize(4);
  s.cp << -1.0, 0.5, 0.0, std::nan("");
  const Eigen::VectorXd a = snapshot::panel_areas(s);
  EXPECT_DOUBLE_EQ(a(0), 6.0);
  EXPECT_DOUBLE_EQ(a(1), 3.0);
  const Eigen::Vector3d d1(1, 1, 1), d2(-2, 3, 0);  // vertex 4 - vertex 0, vertex 3 - vertex 1
  EXPECT_DOUBLE_EQ(a(2), 0.5 * d1.cross(d2).norm());
  EXPECT_EQ(a(3), 0.0);
  // Body panels only, the NaN left out, each weighted by its area.
  const std::vector<WeightedValue> samples = snapshot::area_weighted(s, s.cp, snapshot::PanelKind::Body);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].value, -1.0);
  EXPECT_EQ(samples[0].weight, 6.0);
  EXPECT_EQ(samples[1].weight, 3.0);
  EXPECT_THROW((void)snapshot::area_weighted(s, Eigen::VectorXd::Zero(2), snapshot::PanelKind::Body),
               std::invalid_argument);
}

TEST(Vtp, MixedMeshRoundTripsExactly) {
  const fs::path dir = scratch_dir("vtp_round_trip");
  const snapshot::Snapshot s = mixed_snapshot();
  const std::string path = (dir / "mixed.vtp").string();
  snapshot::write_vtp(path, s);
  expect_same_snapshot(s, snapshot::read_vtp(path));
  EXPECT_EQ(listing(dir), std::set<std::string>{"mixed.vtp"}) << "a temporary file was left behind";
}

TEST(Vtp, BodySystemStepsRoundTripAndAreOptional) {
  const fs::path dir = scratch_dir("vtp_body_system");
  snapshot::Snapshot s = mixed_snapshot();
  snapshot::write_vtp((dir / "none.vtp").string(), s);
  EXPECT_EQ(slurp(dir / "none.vtp").find("body_system"), std::string::npos) << "written though not recorded";
  EXPECT_FALSE(snapshot::read_vtp((dir / "none.vtp").string()).body_system.recorded());
  s.body_system = snapshot::BodySystemSteps{7, 9, 0, 3, 1, 4};
  snapshot::write_vtp((dir / "steps.vtp").string(), s);
  EXPECT_NE(slurp(dir / "steps.vtp").find("<DataArray type=\"Int32\" Name=\"body_system\" NumberOfTuples=\"6\""),
            std::string::npos);
  const snapshot::BodySystemSteps r = snapshot::read_vtp((dir / "steps.vtp").string()).body_system;
  EXPECT_EQ(r.body_influence, 7);
  EXPECT_EQ(r.system, 9);
  EXPECT_EQ(r.preconditioner_body_influence, 0);
  EXPECT_EQ(r.preconditioner_system, 3);
  EXPECT_EQ(r.lu_current, 1);
  EXPECT_EQ(r.factorisations, 4);
}

TEST(Vtp, FileHasTheLayoutVtkExpects) {
  const fs::path dir = scratch_dir("vtp_layout");
  snapshot::write_vtp((dir / "s.vtp").string(), mixed_snapshot());
  const std::string text = slurp(dir / "s.vtp");
  for (const char* expected :
       {"<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">",
        "<Piece NumberOfPoints=\"9\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"6\">",
        "<CellData Scalars=\"cp\">", "<DataArray type=\"Int32\" Name=\"kind\" format=\"binary\">",
        "<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"binary\">",
        "<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"binary\">",
        "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"binary\">",
        "<DataArray type=\"Int64\" Name=\"offsets\" format=\"binary\">",
        "<Array type=\"String\" Name=\"body_names\" NumberOfTuples=\"2\" format=\"binary\">",
        "<DataArray type=\"Int32\" Name=\"step\" NumberOfTuples=\"1\" format=\"binary\">",
        // offsets 4, 8, 11, 15, 19, 22 behind a UInt64 byte count of 48, as one base64 stream
        "MAAAAAAAAAAEAAAAAAAAAAgAAAAAAAAACwAAAAAAAAAPAAAAAAAAABMAAAAAAAAAFgAAAAAAAAA="})
    EXPECT_NE(text.find(expected), std::string::npos) << "missing: " << expected;
}

TEST(Vtp, EmptySnapshotRoundTrips) {
  const fs::path dir = scratch_dir("vtp_empty");
  snapshot::Snapshot s;
  s.vertices.resize(0, 3);
  s.faces.resize(0, 4);
  s.velocity.resize(0, 3);
  snapshot::write_vtp((dir / "e.vtp").string(), s);
  expect_same_snapshot(s, snapshot::read_vtp((dir / "e.vtp").string()));
}

TEST(Vtp, ReadsAsciiArraysAndUInt32Headers) {
  // As VTK writes with SetDataModeToAscii (strings as char codes, each string NUL-ended),
  // except for `mu`, which is binary with an old-style UInt32 header encoded separately.
  const fs::path dir = scratch_dir("vtp_ascii");
  const std::string text = R"(<?xml version="1.0"?>
<!-- hand-written: a quad and a triangle -->
<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian">
  <PolyData>
    <FieldData>
      <Array type="String" Name="body_names" NumberOfTuples="1" format="ascii">
        98 32 -61 -87 0
      </Array>
      <Array type="String" Name="component_names" NumberOfTuples="2" format="ascii">
        98 46 99 0 0
      </Array>
      <DataArray type="Int32" Name="step" NumberOfTuples="1" format="ascii">7</DataArray>
      <DataArray type="Float64" Name="time" NumberOfTuples="1" format="ascii">0.30000000000000004</DataArray>
    </FieldData>
    <Piece NumberOfPoints="4" NumberOfPolys="2">
      <PointData/>
      <CellData Scalars="cp">
        <DataArray type="UInt8" Name="kind" format="ascii">0 1</DataArray>
        <DataArray type="Int64" Name="body_id" format="ascii">0 0</DataArray>
        <DataArray type="Int32" Name="component_id" format="ascii">1 0</DataArray>
        <DataArray type="Float64" Name="mu" format="binary">EAAAAA==AAAAAAAA8D8AAAAAAAAAwA==</DataArray>
        <DataArray type="Float32" Name="sigma" format="ascii">0.5 -0.25</DataArray>
        <DataArray type="Float64" Name="cp" format="ascii">-1e-300 nan</DataArray>
        <DataArray type="Float64" Name="velocity" NumberOfComponents="3" format="ascii">
          1 2 3
          4 5 6
        </DataArray>
      </CellData>
      <Points>
        <DataArray type="Float32" Name="Points" NumberOfComponents="3" format="ascii">
          0 0 0 1 0 0 1 1 0 0 1 0
        </DataArray>
      </Points>
      <Polys>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 2 3 0 2 3</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">4 7</DataArray>
      </Polys>
    </Piece>
  </PolyData>
</VTKFile>
)";
  spit(dir / "a.vtp", text);
  const snapshot::Snapshot s = snapshot::read_vtp((dir / "a.vtp").string());
  EXPECT_EQ(s.step, 7);
  EXPECT_EQ(s.time, 0.1 * 3);
  EXPECT_EQ(s.body_names, std::vector<std::string>{"b é"});
  EXPECT_EQ(s.component_names, (std::vector<std::string>{"b.c", ""}));
  ASSERT_EQ(s.num_faces(), 2);
  EXPECT_EQ(s.faces.row(0), Eigen::RowVector4i(0, 1, 2, 3));
  EXPECT_EQ(s.faces.row(1), Eigen::RowVector4i(0, 2, 3, -1));
  EXPECT_EQ(s.kind(1), 1);
  EXPECT_EQ(s.component_id(0), 1);
  EXPECT_EQ(s.mu(0), 1.0);
  EXPECT_EQ(s.mu(1), -2.0);
  EXPECT_EQ(s.sigma(1), -0.25);
  EXPECT_EQ(s.cp(0), -1e-300);
  EXPECT_TRUE(std::isnan(s.cp(1)));
  EXPECT_EQ(s.velocity(1, 2), 6.0);
  EXPECT_EQ(s.vertices(2, 1), 1.0);
}

TEST(Vtp, RejectsInconsistentSnapshotsNamingTheProblem) {
  const fs::path dir = scratch_dir("vtp_bad_snapshot");
  const std::string path = (dir / "bad.vtp").string();
  snapshot::Snapshot s = mixed_snapshot();
  s.mu.resize(5);
  expect_io_error([&] { snapshot::write_vtp(path, s); }, {path, "mu", "5 rows, expected 6"});
  s = mixed_snapshot();
  s.faces(2, 1) = 9;
  expect_io_error([&] { snapshot::write_vtp(path, s); }, {path, "face 2", "vertex 9"});
  EXPECT_FALSE(fs::exists(path));
}

TEST(Vtp, ReadErrorsNameFileAndProblem) {
  const fs::path dir = scratch_dir("vtp_read_errors");
  const std::string missing = (dir / "missing.vtp").string();
  expect_io_error([&] { (void)snapshot::read_vtp(missing); }, {missing, "No such file or directory"});

  snapshot::write_vtp((dir / "good.vtp").string(), mixed_snapshot());
  const std::string good = slurp(dir / "good.vtp");

  const std::string truncated = (dir / "truncated.vtp").string();
  spit(truncated, good.substr(0, good.size() / 2));
  expect_io_error([&] { (void)snapshot::read_vtp(truncated); }, {truncated, "invalid XML"});

  std::string renamed = good;
  renamed.replace(renamed.find("Name=\"sigma\""), 12, "Name=\"sigmo\"");
  const std::string no_sigma = (dir / "no_sigma.vtp").string();
  spit(no_sigma, renamed);
  expect_io_error([&] { (void)snapshot::read_vtp(no_sigma); }, {no_sigma, "no array named \"sigma\""});

  std::string compressed = good;
  compressed.replace(compressed.find("header_type"), 0, "compressor=\"vtkZLibDataCompressor\" ");
  const std::string zlib = (dir / "zlib.vtp").string();
  spit(zlib, compressed);
  expect_io_error([&] { (void)snapshot::read_vtp(zlib); }, {zlib, "compressed"});

  std::string corrupt = good;
  const std::size_t at = corrupt.find("Name=\"cp\" format=\"binary\">") + 40;
  corrupt[at] = '!';
  const std::string bad_base64 = (dir / "bad_base64.vtp").string();
  spit(bad_base64, corrupt);
  expect_io_error([&] { (void)snapshot::read_vtp(bad_base64); }, {bad_base64, "line", "cp", "base64"});
}

TEST(Pvd, RoundTripsTimesExactlyAndEscapesPaths) {
  const fs::path dir = scratch_dir("pvd");
  const std::vector<std::pair<double, std::string>> entries{{0.0, "snapshots/step_000000.vtp"},
                                                            {0.1 * 3, "snapshots/step_000001.vtp"},
                                                            {1.0 / 3.0, "snapshots/a&b <\"c\">.vtp"},
                                                            {-2.5e-9, "x.vtp"},
                                                            {1e300, "y.vtp"}};
  const std::string path = (dir / "s.pvd").string();
  snapshot::write_pvd(path, entries);
  const auto back = snapshot::read_pvd(path);
  ASSERT_EQ(back.size(), entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    EXPECT_TRUE(same_bits(entries[i].first, back[i].first))
        << "entry " << i << ": expected " << entries[i].first << ", actual " << back[i].first;
    EXPECT_EQ(entries[i].second, back[i].second);
  }
  const std::string text = slurp(path);
  EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("<DataSet timestep=\"0.30000000000000004\" group=\"\" part=\"0\" "
                      "file=\"snapshots/step_000001.vtp\"/>"),
            std::string::npos)
      << text;
  EXPECT_EQ(listing(dir), std::set<std::string>{"s.pvd"});
}

TEST(LoadsCsv, RoundTripsExactDoubles) {
  const fs::path dir = scratch_dir("loads_round_trip");
  const std::vector<std::string> names{"wing.CL", "wing.main.CD", "tail, \"quoted\".CL"};
  {
    snapshot::RunDirectoryWriter writer(dir.string(), snapshot::RunInfo{}, names);
    for (int r = 0; r < 5; ++r) {
      std::vector<double> row;
      for (std::size_t c = 0; c < names.size(); ++c) row.push_back(kAwkward[(r * 3 + c) % 10] * (r + 1));
      writer.write_loads(kAwkward[r] + 0.1 * r, row);
    }
    writer.write_loads(1.0, {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()});
  }
  const snapshot::LoadsTable t = snapshot::read_loads_csv((dir / "loads.csv").string());
  EXPECT_EQ(t.names, names);
  ASSERT_EQ(t.time.size(), 6u);
  ASSERT_EQ(t.rows.size(), 6u);
  for (int r = 0; r < 5; ++r) {
    EXPECT_TRUE(same_bits(t.time[r], kAwkward[r] + 0.1 * r)) << "time row " << r;
    for (std::size_t c = 0; c < names.size(); ++c)
      EXPECT_TRUE(same_bits(t.rows[r][c], kAwkward[(r * 3 + c) % 10] * (r + 1)))
          << "row " << r << " column " << c << ": expected " << kAwkward[(r * 3 + c) % 10] * (r + 1) << ", actual "
          << t.rows[r][c];
  }
  EXPECT_EQ(t.rows[5][0], std::numeric_limits<double>::infinity());
  EXPECT_EQ(t.rows[5][1], -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(t.rows[5][2]));
  const std::string text = slurp(dir / "loads.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), "time,wing.CL,wing.main.CD,\"tail, \"\"quoted\"\".CL\"");
}

TEST(LoadsCsv, MalformedFilesNameFileAndLine) {
  const fs::path dir = scratch_dir("loads_malformed");
  const auto check = [&](const std::string& name, const std::string& text, std::initializer_list<std::string> parts) {
    const std::string path = (dir / name).string();
    spit(path, text);
    std::vector<std::string> all{path};
    all.insert(all.end(), parts.begin(), parts.end());
    try {
      (void)snapshot::read_loads_csv(path);
      ADD_FAILURE() << name << ": expected IoError";
    } catch (const IoError& e) {
      for (const std::string& part : all)
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what() << " lacks " << part;
    }
  };
  check("empty.csv", "", {"empty file"});
  check("header.csv", "t,a\n0,1\n", {":1:", "\"t\", expected \"time\""});
  check("count.csv", "time,a,b\n0,1,2\n0.5,1\n1,2,3\n", {":3:", "2 values, expected 3"});
  check("number.csv", "time,a\n0,1\n0.5,x1\n", {":3:", "column 2 (a)", "\"x1\" is not a number"});
  check("blank.csv", "time,a\n0,1\n\n1,2\n", {":3:", "blank line"});
  check("twice.csv", "time,a,a\n", {":1:", "\"a\" appears twice"});
  check("torn_middle.csv", "time,a,b\n0,1\n0,1,2\n", {":2:", "2 values"});
  const std::string missing = (dir / "none.csv").string();
  expect_io_error([&] { (void)snapshot::read_loads_csv(missing); }, {missing, "No such file or directory"});
}

TEST(LoadsCsv, ToleratesCrlfBlankEndAndATornLastRow) {
  const fs::path dir = scratch_dir("loads_tolerant");
  spit(dir / "crlf.csv", "time,a\r\n0,1.5\r\n1, 2.5 \r\n\r\n");
  const snapshot::LoadsTable crlf = snapshot::read_loads_csv((dir / "crlf.csv").string());
  ASSERT_EQ(crlf.rows.size(), 2u);
  EXPECT_EQ(crlf.rows[1][0], 2.5);
  // A kill during an append leaves an unterminated partial row: dropped.
  spit(dir / "torn.csv", "time,a,b\n0,1,2\n0.5,1");
  EXPECT_EQ(snapshot::read_loads_csv((dir / "torn.csv").string()).rows.size(), 1u);
  // A complete row that merely lacks the final newline (an editor saved it): kept.
  spit(dir / "unterminated.csv", "time,a,b\n0,1,2\n0.5,1,2");
  EXPECT_EQ(snapshot::read_loads_csv((dir / "unterminated.csv").string()).rows.size(), 2u);
}

snapshot::RunInfo sample_info() {
  snapshot::RunInfo info;
  info.case_name = "two_wings";
  info.case_description = "Two \"wings\" in tandem\nsecond line";
  info.case_file = "cases/02_tandem/case.yaml";
  info.case_yaml = "name: two_wings\nbodies:\n  - name: wing\n    span: 2.0  # [m]\n";
  info.upanel_version = "0.1.0";
  info.git_revision = "";
  info.started_utc = "2024-05-01T12:00:00Z";
  info.machine = "x86_64, 2 cores";
  info.threads = 2;
  info.bodies = {{{"name", "wing"}, {"panels", "120"}, {"s_ref", "2.5"}, {"alpha", "5 deg"}},
                 {{"name", "tail é"}, {"panels", "48"}}};
  info.products = {{"animation", "animation.mp4"}, {"frames", "frames"}};
  return info;
}

TEST(RunDirectory, WriterAndReaderRoundTrip) {
  const fs::path dir = scratch_dir("run_round_trip") / "nested" / "run";  // parents are created
  const std::vector<std::string> names{"wing.CL", "wing.CD"};
  snapshot::RunDirectoryWriter writer(dir.string(), sample_info(), names);
  snapshot::Snapshot s = mixed_snapshot();
  for (int step = 0; step < 3; ++step) {
    s.step = step;
    s.time = 0.1 * step;
    writer.write_step(s, {0.5 + step, -0.01 * step});
    if (step == 1) writer.write_loads(0.15, {1.75, -0.015});  // a step without a snapshot
  }
  // Before finish, a killed run still has a readable manifest.
  {
    const snapshot::RunDirectory mid = snapshot::read_run_directory(dir.string());
    EXPECT_EQ(mid.summary.status, snapshot::RunStatus::Interrupted);
    EXPECT_EQ(mid.summary.steps_completed, 4);
    EXPECT_EQ(mid.summary.body_panels, 4);
    EXPECT_EQ(mid.summary.wake_panels, 2);
    EXPECT_NE(mid.summary.message.find("snapshot step 2"), std::string::npos) << mid.summary.message;
  }
  snapshot::RunSummary summary;
  summary.status = snapshot::RunStatus::NumericalFailure;
  summary.message = "wake blow-up at step 3, body wing";
  summary.steps_completed = 3;
  summary.body_panels = 4;
  summary.wake_panels = 2;
  summary.wall_seconds = 1.25;
  summary.phase_seconds = {{"assembly", 0.5}, {"solve", 0.25}, {"output", 1.0 / 3.0}};
  summary.diagnostics = {{"solve.residual", 1e-15},
                         {"trefftz.wing.CDi", std::numeric_limits<double>::quiet_NaN()},
                         {"inf", std::numeric_limits<double>::infinity()}};
  writer.finish(summary);

  const snapshot::RunDirectory run = snapshot::read_run_directory(dir.string());
  const snapshot::RunInfo info = sample_info();
  EXPECT_EQ(run.directory, dir.string());
  EXPECT_EQ(run.info.case_name, info.case_name);
  EXPECT_EQ(run.info.case_description, info.case_description);
  EXPECT_EQ(run.info.case_file, info.case_file);
  EXPECT_EQ(run.info.case_yaml, info.case_yaml);
  EXPECT_EQ(run.info.upanel_version, info.upanel_version);
  EXPECT_EQ(run.info.git_revision, info.git_revision);
  EXPECT_EQ(run.info.started_utc, info.started_utc);
  EXPECT_EQ(run.info.machine, info.machine);
  EXPECT_EQ(run.info.threads, info.threads);
  EXPECT_EQ(run.info.bodies, info.bodies);
  EXPECT_EQ(run.info.products, info.products);

  EXPECT_EQ(run.summary.status, summary.status);
  EXPECT_EQ(run.summary.message, summary.message);
  EXPECT_EQ(run.summary.steps_completed, summary.steps_completed);
  EXPECT_EQ(run.summary.body_panels, summary.body_panels);
  EXPECT_EQ(run.summary.wake_panels, summary.wake_panels);
  EXPECT_EQ(run.summary.wall_seconds, summary.wall_seconds);
  EXPECT_EQ(run.summary.phase_seconds, summary.phase_seconds);
  ASSERT_EQ(run.summary.diagnostics.size(), 3u);
  EXPECT_EQ(run.summary.diagnostics.at("solve.residual"), 1e-15);
  EXPECT_TRUE(std::isnan(run.summary.diagnostics.at("trefftz.wing.CDi")))
      << "NaN diagnostic read back as " << run.summary.diagnostics.at("trefftz.wing.CDi");
  EXPECT_TRUE(std::isnan(run.summary.diagnostics.at("inf"))) << "non-finite values are stored as null";

  EXPECT_EQ(run.loads.names, names);
  EXPECT_EQ(run.loads.time, (std::vector<double>{0.0, 0.1, 0.15, 0.2}));
  ASSERT_EQ(run.loads.rows.size(), 4u);
  EXPECT_EQ(run.loads.rows[2], (std::vector<double>{1.75, -0.015}));
  EXPECT_EQ(run.loads.rows[3], (std::vector<double>{2.5, -0.02}));

  ASSERT_EQ(run.snapshots.size(), 3u);
  EXPECT_EQ(run.snapshots[2].first, 0.2);
  EXPECT_EQ(run.snapshots[2].second, "snapshots/step_000002.vtp");
  s.step = 2;
  s.time = 0.2;
  expect_same_snapshot(s, snapshot::read_vtp((dir / run.snapshots[2].second).string()));

  const std::string manifest = slurp(dir / "manifest.json");
  EXPECT_NE(manifest.find("\"trefftz.wing.CDi\": null"), std::string::npos) << manifest;
  EXPECT_EQ(manifest.find("nan"), std::string::npos) << "NaN must not appear in JSON";
  EXPECT_EQ(manifest.find("inf\": inf"), std::string::npos);

  EXPECT_EQ(listing(dir), (std::set<std::string>{"manifest.json", "loads.csv", "snapshots.pvd", "snapshots",
                                                 "snapshots/step_000000.vtp", "snapshots/step_000001.vtp",
                                                 "snapshots/step_000002.vtp"}))
      << "only complete files, no temporaries";
}

TEST(RunDirectory, RewrittenStepReplacesItsPvdEntryAndMisuseThrows) {
  const fs::path dir = scratch_dir("run_rewrite");
  snapshot::RunDirectoryWriter writer(dir.string(), sample_info(), {"a", "b"});
  snapshot::Snapshot s = mixed_snapshot();
  writer.write_step(s, {1.0, 2.0});
  s.time = 7.5;
  writer.write_step(s, {3.0, 4.0});  // same step number: same file, one pvd entry
  const snapshot::RunDirectory run = snapshot::read_run_directory(dir.string());
  ASSERT_EQ(run.snapshots.size(), 1u);
  EXPECT_EQ(run.snapshots[0], (std::pair<double, std::string>{7.5, "snapshots/step_000042.vtp"}));
  EXPECT_EQ(run.loads.rows.size(), 2u);
  EXPECT_THROW(writer.write_loads(8.0, {1.0}), std::invalid_argument);
  EXPECT_THROW(writer.write_step(s, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(snapshot::RunDirectoryWriter(dir.string(), sample_info(), {"a", "a"}), std::invalid_argument);
  EXPECT_EQ(snapshot::read_loads_csv((dir / "loads.csv").string()).rows.size(), 2u)
      << "a refused row must not be written";
}

TEST(RunDirectory, FreshWriterIsReadableAndRemovesStaleFiles) {
  const fs::path dir = scratch_dir("run_stale");
  fs::create_directories(dir / "snapshots");
  spit(dir / "snapshots" / "step_000099.vtp", "stale");
  spit(dir / "snapshots" / ".step_000001.vtp.tmp.123.4", "stale temporary");
  spit(dir / ".manifest.json.tmp.77.0", "stale temporary");
  spit(dir / "snapshots" / "notes.txt", "the user's own file");
  snapshot::RunDirectoryWriter writer(dir.string(), sample_info(), {"a.CL"});
  EXPECT_EQ(listing(dir),
            (std::set<std::string>{"manifest.json", "loads.csv", "snapshots.pvd", "snapshots", "snapshots/notes.txt"}));
  const snapshot::RunDirectory run = snapshot::read_run_directory(dir.string());
  EXPECT_EQ(run.summary.status, snapshot::RunStatus::Interrupted);
  EXPECT_EQ(run.loads.names, std::vector<std::string>{"a.CL"});
  EXPECT_TRUE(run.loads.rows.empty());
  EXPECT_TRUE(run.snapshots.empty());
}

TEST(RunDirectory, InterruptedRunDropsRowsTheManifestDoesNotVouchFor) {
  const fs::path dir = scratch_dir("run_torn");
  {
    snapshot::RunDirectoryWriter writer(dir.string(), sample_info(), {"a"});
    writer.write_loads(0.0, {1.0});
    writer.write_loads(0.5, {2.0});
  }
  // As if killed mid-append: a partial row that happens to parse ("3.25" cut to "3.2").
  std::ofstream(dir / "loads.csv", std::ios::app) << "1,3.2";
  EXPECT_EQ(snapshot::read_loads_csv((dir / "loads.csv").string()).rows.size(), 3u);
  EXPECT_EQ(snapshot::read_run_directory(dir.string()).loads.rows.size(), 2u);
}

TEST(RunDirectory, DirectoryUnderARegularFileGivesIoErrorNamingThePath) {
  const fs::path dir = scratch_dir("run_under_file");
  spit(dir / "plain_file", "x");
  const std::string under_file = (dir / "plain_file" / "run").string();
  expect_io_error([&] { snapshot::RunDirectoryWriter w(under_file, snapshot::RunInfo{}, {}); },
                  {under_file, "Not a directory"});
  const std::string is_file = (dir / "plain_file").string();
  expect_io_error([&] { snapshot::RunDirectoryWriter w(is_file, snapshot::RunInfo{}, {}); }, {is_file});
}

TEST(RunDirectory, ReadOnlyDirectoryGivesIoErrorNamingThePath) {
  if (::geteuid() == 0) {
    // Root may write anywhere on disk, but not under /proc: that still exercises the error.
    const std::string inside = "/proc/upanel_run_dir_test/run";
    expect_io_error([&] { snapshot::RunDirectoryWriter w(inside, snapshot::RunInfo{}, {}); }, {inside});
    return;
  }
  const fs::path dir = scratch_dir("run_read_only");
  const fs::path ro = dir / "read_only";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
  const std::string inside = (ro / "run").string();
  expect_io_error([&] { snapshot::RunDirectoryWriter w(inside, snapshot::RunInfo{}, {}); },
                  {inside, "Permission denied"});
  fs::permissions(ro, fs::perms::owner_all);
}

TEST(RunDirectory, RejectsNewerSchemaAndBadManifests) {
  const fs::path dir = scratch_dir("run_schema");
  { snapshot::RunDirectoryWriter writer(dir.string(), sample_info(), {"a"}); }
  std::string manifest = slurp(dir / "manifest.json");
  const std::string manifest_path = (dir / "manifest.json").string();

  std::string newer = manifest;
  newer.replace(newer.find("\"schema_version\": 1"), 19, "\"schema_version\": 2");
  spit(manifest_path, newer);
  expect_io_error([&] { (void)snapshot::read_run_directory(dir.string()); },
                  {manifest_path, "schema_version 2 is newer"});

  std::string bad_type = manifest;
  bad_type.replace(bad_type.find("\"threads\": 2"), 12, "\"threads\": \"two\"");
  spit(manifest_path, bad_type);
  expect_io_error([&] { (void)snapshot::read_run_directory(dir.string()); },
                  {manifest_path, "run.threads", "expected an integer"});

  spit(manifest_path, manifest.substr(0, manifest.size() / 2));
  expect_io_error([&] { (void)snapshot::read_run_directory(dir.string()); }, {manifest_path, "not valid JSON"});

  const std::string nowhere = (dir / "nowhere").string();
  expect_io_error([&] { (void)snapshot::read_run_directory(nowhere); }, {"manifest.json", "No such file or directory"});
}

TEST(RunDirectory, RecordProductsKeepsTheRestOfTheManifest) {
  const fs::path dir = scratch_dir("run_products");
  snapshot::RunInfo info = sample_info();
  info.products.clear();
  {
    snapshot::RunDirectoryWriter writer(dir.string(), info, {"a"});
    snapshot::RunSummary summary;
    summary.diagnostics["x"] = std::numeric_limits<double>::quiet_NaN();
    writer.finish(summary);
  }
  snapshot::record_products(dir.string(), {{"frames", "frames"}, {"animation", "animation.mp4"}});
  snapshot::record_products(dir.string(), {{"report", "report.html"}, {"frames", "frames2"}});
  const snapshot::RunDirectory run = snapshot::read_run_directory(dir.string());
  EXPECT_EQ(run.info.products, (std::vector<std::pair<std::string, std::string>>{
                                   {"frames", "frames2"}, {"animation", "animation.mp4"}, {"report", "report.html"}}));
  EXPECT_EQ(run.summary.status, snapshot::RunStatus::Completed);
  EXPECT_TRUE(std::isnan(run.summary.diagnostics.at("x")));
  EXPECT_EQ(run.info.bodies, info.bodies);
  EXPECT_THROW(snapshot::record_products(dir.string(), {{"loads", "x.csv"}}), std::invalid_argument);
}

TEST(AtomicWrite, ReplacesWholeAndLeavesNoTemporary) {
  const fs::path dir = scratch_dir("atomic");
  const std::string path = (dir / "f.txt").string();
  snapshot::write_file_atomic(path, "first");
  snapshot::write_file_atomic(path, "second, longer content");
  EXPECT_EQ(slurp(path), "second, longer content");
  EXPECT_EQ(listing(dir), std::set<std::string>{"f.txt"});
  const std::string bad = (dir / "no_such_dir" / "f.txt").string();
  expect_io_error([&] { snapshot::write_file_atomic(bad, "x"); }, {bad, "No such file or directory"});
  // A directory in the way of the rename: the temporary must not stay behind.
  fs::create_directories(dir / "is_a_dir" / "child");
  const std::string blocked = (dir / "is_a_dir").string();
  expect_io_error([&] { snapshot::write_file_atomic(blocked, "x"); }, {blocked});
  EXPECT_EQ(listing(dir), (std::set<std::string>{"f.txt", "is_a_dir", "is_a_dir/child"}));
}

// --- side tables and validation.json ------------------------------------------------------------

TEST(Steps, WrittenRowsReadBackWithEveryPhase) {
  const fs::path dir = scratch_dir("steps");
  snapshot::RunInfo info;
  info.case_name = "s";
  snapshot::RunDirectoryWriter w(dir.string(), info, {"wing.CL"});
  snapshot::StepRow a;
  a.step = 1;
  a.time = 0.25;
  a.wake_panels = 16;
  a.solver = "gmres";
  a.iterations = 7;
  a.residual = 3.1e-9;
  a.seconds = 1.0 / 3.0;
  a.phase_seconds.assign(snapshot::step_phases().size(), 0.0);
  a.phase_seconds[1] = 0.125;
  snapshot::append_step(w, a);
  const std::vector<snapshot::StepRow> back = snapshot::read_steps((dir / "steps.csv").string());
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].solver, "gmres");
  EXPECT_EQ(back[0].iterations, 7);
  EXPECT_EQ(back[0].wake_panels, 16);
  EXPECT_EQ(back[0].seconds, 1.0 / 3.0) << "numbers round-trip exactly";
  EXPECT_EQ(back[0].phase_seconds, a.phase_seconds);
  spit(dir / "short.csv", "step,time,wake_panels,solver,iterations,residual\n");
  EXPECT_THROW((void)snapshot::read_steps((dir / "short.csv").string()), IoError) << "no seconds column";
}

TEST(Cuts, RowsRoundTripAndMeasuredCurvesFindEveryKind) {
  const fs::path dir = scratch_dir("cuts");
  snapshot::RunInfo info;
  info.case_name = "s";
  snapshot::RunDirectoryWriter w(dir.string(), info, {"wing.CL"});
  // Two steps of a cut: the measured curve is the last one's.
  snapshot::append_cuts(w, {{3, 0.3, "top", "body", 7, -0.5, 0.1, 0.0, 0.2, 0.25},
                            {3, 0.3, "top", "body", 8, 0.5, 1.1, 0.0, 0.2, 1.0 / 3.0}});
  snapshot::append_cuts(w, {{5, 0.5, "top", "body", 7, -0.5, 0.1, 0.0, 0.2, -0.75}});
  const std::vector<snapshot::CutRow> cuts = snapshot::read_cuts((dir / "cuts.csv").string());
  ASSERT_EQ(cuts.size(), 3u);
  EXPECT_EQ(cuts[1].cp, 1.0 / 3.0) << "numbers round-trip exactly";
  EXPECT_EQ(cuts[1].panel, 8);
  EXPECT_EQ(slurp(dir / "cuts.csv").substr(0, 35), "step,time,cut,body,panel,s,x,y,z,Cp");

  snapshot::LoadsTable loads;
  loads.names = {"wing.CL"};
  loads.time = {0.0, 0.1};
  loads.rows = {{0.5}, {0.6}};
  const std::vector<snapshot::ChordwiseRow> chord{{5, 0.5, "wing", "main", 2, 0.5, 0.48, "upper", 0.75, -0.2},
                                                  {5, 0.5, "wing", "main", 2, 0.5, 0.48, "upper", 0.25, -0.9},
                                                  {5, 0.5, "wing", "main", 2, 0.5, 0.48, "lower", 0.25, 0.1}};
  const auto column = snapshot::measured_curve("wing.CL", loads, nullptr, cuts, chord, {});
  ASSERT_TRUE(column);
  EXPECT_EQ(column->x_name, "time");
  EXPECT_EQ(column->y, (std::vector<double>{0.5, 0.6}));
  const auto cut = snapshot::measured_curve("cut:top", loads, nullptr, cuts, chord, {});
  ASSERT_TRUE(cut);
  EXPECT_EQ(cut->x_name, "s");
  EXPECT_EQ(cut->x, (std::vector<double>{-0.5}));
  EXPECT_EQ(cut->y, (std::vector<double>{-0.75})) << "the last step's rows";
  const auto upper = snapshot::measured_curve("chordwise:wing.main@0.5:upper", loads, nullptr, cuts, chord, {});
  ASSERT_TRUE(upper);
  EXPECT_EQ(upper->x, (std::vector<double>{0.25, 0.75})) << "ordered by x/c";
  EXPECT_EQ(upper->y, (std::vector<double>{-0.9, -0.2}));
  for (const char* none : {"wing.CD", "cut:bottom", "chordwise:wing.main@0.7:upper", "chordwise:wing.main@0.5:side",
                           "chordwise:wing@0.5:upper", "chordwise:wing.main@x:upper"})
    EXPECT_FALSE(snapshot::measured_curve(none, loads, nullptr, cuts, chord, {})) << none;
}

TEST(Flight, MeasuredCurvesNameAFreeBodysFlightCsvColumn) {
  // flight:BODY.COLUMN: that body's rows of flight.csv against time, the column as written
  // (p in rad/s); every column of flight_curve_columns() reads the field the file holds.
  const fs::path dir = scratch_dir("flight");
  snapshot::RunInfo info;
  info.case_name = "f";
  snapshot::RunDirectoryWriter w(dir.string(), info, {"wing.CL"});
  std::vector<snapshot::FlightRow> rows;
  for (int step = 0; step < 3; ++step)
    for (const char* body : {"wing", "small"}) {
      snapshot::FlightRow r;
      r.step = step;
      r.time = 0.5 * step;
      r.body = body;
      // Distinct values everywhere: column k of the state and loads holds 100 step + k (+ 0.5 for "small").
      double v = 100.0 * step + (std::string(body) == "small" ? 0.5 : 0.0);
      for (Eigen::Vector3d* x : {&r.position, &r.velocity}) *x = Eigen::Vector3d(v + 1, v + 2, v + 3), v += 3;
      r.attitude = Eigen::Vector4d(v + 1, v + 2, v + 3, v + 4);
      v += 4;
      for (Eigen::Vector3d* x : {&r.rates, &r.euler_deg, &r.load_factor, &r.force, &r.moment})
        *x = Eigen::Vector3d(v + 1, v + 2, v + 3), v += 3;
      r.coupled = step > 0;
      r.solves = step + 1;
      r.change = step * 1e-7 / 3.0;
      rows.push_back(r);
    }
  snapshot::append_flight(w, rows);
  const std::vector<snapshot::FlightRow> flight = snapshot::read_flight((dir / "flight.csv").string());
  ASSERT_EQ(flight.size(), 6u);
  EXPECT_EQ(flight[5].solves, 3);
  EXPECT_EQ(flight[5].change, 2e-7 / 3.0) << "the coupling's change round-trips exactly";

  const snapshot::LoadsTable loads;
  const std::vector<std::string>& columns = flight_curve_columns();
  ASSERT_EQ(columns.size(), 25u);
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const auto m = snapshot::measured_curve("flight:small." + columns[k], loads, nullptr, {}, {}, flight);
    ASSERT_TRUE(m) << columns[k];
    EXPECT_EQ(m->x_name, "time");
    EXPECT_EQ(m->x, (std::vector<double>{0.0, 0.5, 1.0})) << "one row per step, small's only";
    const double c = static_cast<double>(k + 1) + 0.5;
    EXPECT_EQ(m->y, (std::vector<double>{c, 100.0 + c, 200.0 + c})) << columns[k];
  }
  // The header of flight.csv names the same columns, after step, time and body.
  const std::string header = slurp(dir / "flight.csv").substr(0, slurp(dir / "flight.csv").find('\n'));
  std::string expected = "step,time,body";
  for (const std::string& c : columns) expected += "," + c;
  EXPECT_EQ(header, expected + ",coupled,solves,change");
  {
    // A flight.csv without the coupling's report (solves, change) still resumes: they are not
    // part of the state.
    const std::string text = slurp(dir / "flight.csv");
    std::string old;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      for (int cut = 0; cut < 2; ++cut) line = line.substr(0, line.rfind(','));
      old += line + "\n";
    }
    const fs::path file = dir / "old_flight.csv";
    std::ofstream(file) << old;
    const std::vector<snapshot::FlightRow> back = snapshot::read_flight(file.string());
    ASSERT_EQ(back.size(), 6u);
    EXPECT_EQ(back[5].solves, 1);
    EXPECT_EQ(back[5].change, 0.0);
    EXPECT_EQ(back[5].moment, flight[5].moment);
  }

  const auto p = snapshot::measured_curve("flight:wing.p", loads, nullptr, {}, {}, flight);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->y, (std::vector<double>{11.0, 111.0, 211.0}));
  for (const char* none : {"flight:wing.coupled", "flight:wing.step", "flight:wing.body", "flight:wing.P",
                           "flight:wing.roll", "flight:nobody.p", "flight:wing", "flight:.p", "flight:wing.", "wing.p"})
    EXPECT_FALSE(snapshot::measured_curve(none, loads, nullptr, {}, {}, flight)) << none;
  EXPECT_FALSE(snapshot::measured_curve("flight:wing.p", loads, nullptr, {}, {}, {})) << "no flight.csv";
}

TEST(Sections, WrittenRowsReadBackAndATornLastRowIsDropped) {
  const fs::path dir = scratch_dir("sections");
  snapshot::RunInfo info;
  info.case_name = "s";
  snapshot::RunDirectoryWriter w(dir.string(), info, {"wing.CL"});
  const std::vector<snapshot::SectionRow> rows{
      {1, 0.1, "wing", "main", 0, -2.9, -0.97, -2.9, 1.0, 0.7, 0.19, -0.19},
      {1, 0.1, "wing", "tail", 1, 0.25, 0.5, 1.0 / 3.0, 0.5, -0.0, 1e-300, 2.0}};
  snapshot::append_sections(w, rows);
  const std::vector<snapshot::SectionRow> back = snapshot::read_sections((dir / "sections.csv").string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].body, "wing");
  EXPECT_EQ(back[1].component, "tail");
  EXPECT_EQ(back[1].y, 1.0 / 3.0) << "numbers round-trip exactly";
  EXPECT_EQ(back[1].span, 0.25);
  EXPECT_EQ(back[1].eta, 0.5);
  EXPECT_TRUE(std::signbit(back[1].cl));
  EXPECT_EQ(slurp(dir / "sections.csv").substr(0, 57), "step,time,body,component,strip,span,eta,y,chord,Cl,Cd,Cm\n");

  // A table written before component, span and eta were added still reads.
  spit(dir / "old.csv", "step,time,body,strip,y,chord,Cl,Cd,Cm\n1,0.1,wing,0,-2.9,1,0.7,0.19,-0.19\n");
  const std::vector<snapshot::SectionRow> old = snapshot::read_sections((dir / "old.csv").string());
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].component, "");
  EXPECT_EQ(old[0].span, -2.9);

  spit(dir / "torn.csv", "step,time,body,strip,y,chord,Cl,Cd,Cm\n1,0.1,wing,0,-2.9,1,0.7,0.19,-0.19\n1,0.1,wi");
  EXPECT_EQ(snapshot::read_sections((dir / "torn.csv").string()).size(), 1u);
  spit(dir / "broken.csv", "step,time,body,strip,y,chord,Cl,Cd,Cm\n1,0.1,wing\n1,0.1,wing,0,-2.9,1,0.7,0.19,-0.19\n");
  EXPECT_THROW((void)snapshot::read_sections((dir / "broken.csv").string()), IoError);
  spit(dir / "nocol.csv", "step,time,body,strip,y,chord,Cl,Cd\n");
  EXPECT_THROW((void)snapshot::read_sections((dir / "nocol.csv").string()), IoError);
  spit(dir / "bad.csv", "step,time,body,strip,y,chord,Cl,Cd,Cm\n1,0.1,wing,0,x,1,0.7,0.19,-0.19\n");
  try {
    (void)snapshot::read_sections((dir / "bad.csv").string());
    FAIL() << "a bad cell is an error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2:14: column 'y': 'x' is not a number"), std::string::npos)
        << e.what();
  }
}

TEST(Probes, OneColumnPerProbeReadAsALoadsTable) {
  const fs::path dir = scratch_dir("probes");
  snapshot::RunInfo info;
  info.case_name = "p";
  snapshot::RunDirectoryWriter w(dir.string(), info, {"wing.CL"});
  snapshot::append_probes(w, 0.0, {"nose", "tail"}, {1.0, -0.25});
  snapshot::append_probes(w, 0.5, {"nose", "tail"}, {0.9, -0.5});
  const snapshot::LoadsTable t = snapshot::read_probes((dir / "probes.csv").string());
  EXPECT_EQ(t.names, (std::vector<std::string>{"nose.Cp", "tail.Cp"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][1], -0.5);
}

TEST(ValidationFile, WrittenChecksAndCurvesReadBack) {
  const fs::path dir = scratch_dir("validation");
  snapshot::RunInfo info;
  info.case_name = "v";
  snapshot::RunDirectoryWriter w(dir.string(), info, {"wing.CL"});
  spit(dir / "ref.csv", "# comment\ns,phi\n0,0.5\n2,0.67\n");
  snapshot::Validation v;
  snapshot::ValidationCheck c;
  c.name = "Wagner";
  c.quantity = "max |y / y_ref - 1| of wing.CL";
  c.measured = c.error = 0.0254;
  c.error_kind = "relative";
  c.tolerance = 0.03;
  c.pass = true;
  v.checks.push_back(c);
  snapshot::ReferenceCurve r;
  r.name = "lift growth";
  r.x_label = "s";
  r.y_label = "CL/CL_inf";
  r.reference_label = "Wagner";
  r.csv = "ref.csv";
  r.x_column = "s";
  r.y_column = "phi";
  r.against = "wing.CL";
  r.x_scale = 2.0;
  r.y_scale = std::numeric_limits<double>::quiet_NaN();
  r.x_min = 2.0;
  v.curves.push_back(r);
  snapshot::write_validation(dir.string(), v);
  const snapshot::Validation back = snapshot::read_validation((dir / "validation.json").string(), dir.string());
  ASSERT_EQ(back.checks.size(), 1u);
  EXPECT_EQ(back.checks[0].error, 0.0254);
  EXPECT_TRUE(back.checks[0].pass);
  ASSERT_EQ(back.curves.size(), 1u);
  EXPECT_EQ(back.curves[0].x, (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ(back.curves[0].y, (std::vector<double>{0.5, 0.67}));
  EXPECT_TRUE(std::isnan(back.curves[0].y_scale)) << "NaN is written as null and read back as NaN";
  EXPECT_EQ(back.curves[0].x_min, 2.0);
  EXPECT_FALSE(back.curves[0].x_max.has_value());
  spit(dir / "ref.csv", "s,phi\n0,0.5\n2,oops\n");
  EXPECT_THROW((void)snapshot::read_validation((dir / "validation.json").string(), dir.string()), IoError);
}

}  // namespace
}  // namespace upanel
