// Fixture for the vtk_reader test: writes a run directory with our writer plus a JSON sidecar
// of the exact values, or dumps a .vtp read by read_vtp as JSON (for files VTK wrote).
//
//   vtk_fixture_writer write DIR          -> DIR/run/ (3 steps) and DIR/expected.json
//   vtk_fixture_writer dump FILE.vtp OUT  -> OUT: the snapshot read_vtp gives, as JSON
//
// The JSON is written by hand (%.17g, which Python's float() reads back exactly) so this
// program links only upanel::snapshot.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/vtp.hpp"

namespace {

using upanel::snapshot::Snapshot;

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";  // the fixture holds no non-finite array values
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;  // UTF-8 passes through
    }
  }
  return out + "\"";
}

template <class Derived>
std::string json_rows(const Eigen::DenseBase<Derived>& m, bool drop_negative_last = false) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out += i ? ",[" : "[";
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (drop_negative_last && j == m.cols() - 1 && m(i, j) < 0) break;
      if (j) out += ",";
      out += json_number(static_cast<double>(m(i, j)));
    }
    out += "]";
  }
  return out + "]";
}

template <class Derived>
std::string json_list(const Eigen::DenseBase<Derived>& v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? "," : "") + json_number(static_cast<double>(v(i)));
  return out + "]";
}

std::string json_strings(const std::vector<std::string>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? "," : "") + json_string(v[i]);
  return out + "]";
}

std::string snapshot_json(const Snapshot& s, const std::string& file) {
  std::string out = "{";
  out += "\"file\":" + json_string(file);
  out += ",\"step\":" + std::to_string(s.step);
  out += ",\"time\":" + json_number(s.time);
  out += ",\"points\":" + json_rows(s.vertices);
  out += ",\"cells\":" + json_rows(s.faces, true);
  out += ",\"cell_data\":{";
  out += "\"kind\":" + json_list(s.kind);
  out += ",\"body_id\":" + json_list(s.body_id);
  out += ",\"component_id\":" + json_list(s.component_id);
  out += ",\"mu\":" + json_list(s.mu);
  out += ",\"sigma\":" + json_list(s.sigma);
  out += ",\"cp\":" + json_list(s.cp);
  out += ",\"velocity\":" + json_rows(s.velocity);
  out += "}";
  out += ",\"body_names\":" + json_strings(s.body_names);
  out += ",\"component_names\":" + json_strings(s.component_names);
  return out + "}";
}

/// A 2×2 quad wing (body 0) with a triangle, a one-triangle fin (body 1), and a wake strip of
/// `wake_rows` quads behind the wing ending in a triangle. Values are irregular on purpose.
Snapshot make_snapshot(int step, int wake_rows) {
  std::vector<Eigen::RowVector3d> pts;
  std::vector<Eigen::RowVector4i> faces;
  std::vector<int> kind, body, component;
  const auto add_point = [&](double x, double y, double z) {
    pts.emplace_back(x, y, z);
    return static_cast<int>(pts.size()) - 1;
  };
  // wing grid 3×3 points
  int grid[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) grid[i][j] = add_point(0.5 * i, 1.0 / 3.0 * j - 0.3, 0.01 * i * j - 1e-17);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      faces.emplace_back(grid[i][j], grid[i + 1][j], grid[i + 1][j + 1], grid[i][j + 1]);
      kind.push_back(0);
      body.push_back(0);
      component.push_back(j);  // wing.inner, wing.outer
    }
  faces.emplace_back(grid[0][2], grid[1][2], add_point(0.25, 0.5, 1e-300), -1);
  kind.push_back(0);
  body.push_back(0);
  component.push_back(1);
  // fin
  faces.emplace_back(add_point(2.0, 0.0, 0.0), add_point(2.5, 0.0, 0.0), add_point(2.25, 0.0, 0.4), -1);
  kind.push_back(0);
  body.push_back(1);
  component.push_back(2);
  // wake behind the trailing edge (i = 2)
  int prev0 = grid[2][0], prev1 = grid[2][1];
  for (int r = 0; r < wake_rows; ++r) {
    const double x = 1.0 + 0.3 * (r + 1);
    const int a = add_point(x, -0.3, 0.02 * r), b = add_point(x, 1.0 / 3.0 - 0.3, -0.02 * r);
    faces.emplace_back(prev0, a, b, prev1);
    kind.push_back(1);
    body.push_back(0);
    component.push_back(0);
    prev0 = a;
    prev1 = b;
  }
  faces.emplace_back(prev0, add_point(5.0, -0.1, 0.0), prev1, -1);
  kind.push_back(1);
  body.push_back(0);
  component.push_back(1);

  Snapshot s;
  s.step = step;
  s.time = 0.1 * step;
  const auto n = static_cast<Eigen::Index>(faces.size());
  s.vertices.resize(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) s.vertices.row(static_cast<Eigen::Index>(i)) = pts[i];
  s.faces.resize(n, 4);
  s.kind.resize(n);
  s.body_id.resize(n);
  s.component_id.resize(n);
  s.mu.resize(n);
  s.sigma.resize(n);
  s.cp.resize(n);
  s.velocity.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    s.faces.row(i) = faces[k];
    s.kind(i) = kind[k];
    s.body_id(i) = body[k];
    s.component_id(i) = component[k];
    const bool wake = kind[k] == 1;
    s.mu(i) = std::sin(1.0 + i + step) * std::pow(10.0, static_cast<double>(i % 7) - 3.0);
    s.sigma(i) = wake ? 0.0 : -std::cos(0.5 * i) / 3.0;
    s.cp(i) = wake ? 0.0 : 1.0 - std::exp(0.1 * i) + (i == 0 ? 5e-324 : 0.0);
    for (int j = 0; j < 3; ++j) s.velocity(i, j) = wake ? 0.0 : (j + 1) * 10.0 / (i + 7.0) - 1e-12 * step;
  }
  s.body_names = {"wing", "fin \"é\" <&>"};
  s.component_names = {"wing.inner", "wing.outer", "fin \"é\" <&>.main"};
  return s;
}

int write_fixture(const std::filesystem::path& dir) {
  const std::filesystem::path run = dir / "run";
  upanel::snapshot::RunInfo info;
  info.case_name = "vtk_reader_fixture";
  info.case_yaml = "name: vtk_reader_fixture\n";
  info.upanel_version = "fixture";
  info.threads = 1;
  const std::vector<std::string> names{"wing.CL", "wing.CD", "fin \"é\" <&>.CY"};
  upanel::snapshot::RunDirectoryWriter writer(run.string(), info, names);
  std::string steps = "[";
  std::string loads_time = "[", loads_rows = "[";
  for (int step = 0; step < 3; ++step) {
    const Snapshot s = make_snapshot(step, step + 1);
    const std::vector<double> loads{0.4 + 0.1 * step, -1.0 / (3.0 + step), 1e-20 * step};
    writer.write_step(s, loads);
    char file[64];
    std::snprintf(file, sizeof(file), "snapshots/step_%06d.vtp", step);
    steps += (step ? "," : "") + snapshot_json(s, file);
    loads_time += (step ? "," : "") + json_number(s.time);
    loads_rows += std::string(step ? "," : "") + "[" + json_number(loads[0]) + "," + json_number(loads[1]) + "," +
                  json_number(loads[2]) + "]";
  }
  upanel::snapshot::RunSummary summary;
  summary.steps_completed = 3;
  summary.diagnostics["not_a_number"] = std::numeric_limits<double>::quiet_NaN();
  summary.diagnostics["residual"] = 1e-14;
  writer.finish(summary);

  const std::string json = "{\"run\":\"run\",\"pvd\":\"snapshots.pvd\",\"steps\":" + steps + "]" +
                           ",\"loads\":{\"names\":" + json_strings(names) + ",\"time\":" + loads_time + "]" +
                           ",\"rows\":" + loads_rows + "]}" + ",\"null_diagnostic\":\"not_a_number\"}\n";
  upanel::snapshot::write_file_atomic((dir / "expected.json").string(), json);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "write" && argc == 3) return write_fixture(argv[2]);
    if (mode == "dump" && argc == 4) {
      upanel::snapshot::write_file_atomic(argv[3], snapshot_json(upanel::snapshot::read_vtp(argv[2]), argv[2]) + "\n");
      return 0;
    }
    std::fprintf(stderr, "usage: %s write DIR | dump FILE.vtp OUT.json\n", argv[0]);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vtk_fixture_writer: %s\n", e.what());
    return 1;
  }
}
