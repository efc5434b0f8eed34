// Synthetic run directories for the report tests (see fixtures.hpp).
#include "fixtures.hpp"
#include "common/text.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "png.hpp"
#include "solver/snapshot/run_dir.hpp"
#include "solver/snapshot/tables.hpp"
#include "support/reference_table.hpp"

namespace upanel::testing {
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kCoefficients{"CL", "CD", "CY", "Croll", "CM", "Cn", "CFx", "CFy", "CFz"};

/// A rational stand-in for Wagner's function (no exp: identical on every libm).
double phi(double s) { return 1.0 - 0.165 / (1.0 + 0.0455 * s) - 0.335 / (1.0 + 0.3 * s); }

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// Nine coefficients from CL, CD, CM (wind axes at a small incidence; lateral ones zero to round-off).
std::vector<double> coefficients(double cl, double cd, double cm, double roundoff) {
  // cos/sin of 5 deg, written out so no libm call is involved.
  const double c = 0.99619469809174555, s = 0.087155742747658166;
  return {cl, cd, roundoff, 0.5 * roundoff, cm, -roundoff, cd * c - cl * s, roundoff, cl * c + cd * s};
}

/// Appends a quad panel to the snapshot arrays.
struct MeshBuilder {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector4i> faces;
  std::vector<int> kind, body, component;
  std::vector<double> cp, mu;
  int vertex(const Eigen::Vector3d& p) {
    vertices.push_back(p);
    return static_cast<int>(vertices.size()) - 1;
  }
  void quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
            int k, int bd, int comp, double cp_value, double mu_value) {
    faces.emplace_back(vertex(a), vertex(b), vertex(c), vertex(d));
    kind.push_back(k);
    body.push_back(bd);
    component.push_back(comp);
    cp.push_back(cp_value);
    mu.push_back(mu_value);
  }
  void triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, int bd, int comp,
                double cp_value) {
    faces.emplace_back(vertex(a), vertex(b), vertex(c), -1);
    kind.push_back(0);
    body.push_back(bd);
    component.push_back(comp);
    cp.push_back(cp_value);
    mu.push_back(0.0);
  }
  snapshot::Snapshot snapshot(int step, double time) const {
    snapshot::Snapshot s;
    s.step = step;
    s.time = time;
    const auto n = static_cast<Eigen::Index>(vertices.size());
    const auto f = static_cast<Eigen::Index>(faces.size());
    s.vertices.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) s.vertices.row(i) = vertices[static_cast<std::size_t>(i)].transpose();
    s.faces.resize(f, 4);
    s.kind.resize(f);
    s.body_id.resize(f);
    s.component_id.resize(f);
    s.mu.resize(f);
    s.sigma = Eigen::VectorXd::Zero(f);
    s.cp.resize(f);
    s.velocity = Eigen::MatrixX3d::Zero(f, 3);
    for (Eigen::Index i = 0; i < f; ++i) {
      const auto k = static_cast<std::size_t>(i);
      s.faces.row(i) = faces[k].transpose();
      s.kind(i) = kind[k];
      s.body_id(i) = body[k];
      s.component_id(i) = component[k];
      s.mu(i) = mu[k];
      s.cp(i) = cp[k];
    }
    s.body_names = {"aircraft", "balloon"};
    s.component_names = {"aircraft.wing", "aircraft.tail", "balloon.balloon"};
    return s;
  }
};

/// Wing (8 x 4 quads), tail (4 x 2), balloon (an octahedron of 8 triangles) and `rows` wake rows.
snapshot::Snapshot flyby_snapshot(int step, double time, int rows, double lift) {
  MeshBuilder m;
  const auto P = [](double x, double y, double z) { return Eigen::Vector3d(x, y, z); };
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 4; ++j) {
      const double y0 = -3.0 + 0.75 * i, y1 = y0 + 0.75, x0 = 0.25 * j, x1 = x0 + 0.25;
      const double yc = 0.5 * (y0 + y1) / 3.0, xc = 0.5 * (x0 + x1);
      m.quad(P(x0, y0, 0), P(x1, y0, 0), P(x1, y1, 0), P(x0, y1, 0), 0, 0, 0,
             -lift * (1.0 - xc) * (1.0 - yc * yc) * 2.0 + 0.2, 0.0);
    }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) {
      const double y0 = -1.0 + 0.5 * i, x0 = 3.0 + 0.25 * j;
      m.quad(P(x0, y0, 0.3), P(x0 + 0.25, y0, 0.3), P(x0 + 0.25, y0 + 0.5, 0.3), P(x0, y0 + 0.5, 0.3), 0, 0, 1,
             -0.3 * lift, 0.0);
    }
  const Eigen::Vector3d c(1.0, 6.0, 0.5);
  const Eigen::Vector3d px = c + P(0.8, 0, 0), nx = c - P(0.8, 0, 0), py = c + P(0, 0.8, 0), ny = c - P(0, 0.8, 0),
                        pz = c + P(0, 0, 0.8), nz = c - P(0, 0, 0.8);
  m.triangle(px, py, pz, 1, 2, -0.6);
  m.triangle(py, nx, pz, 1, 2, 0.4);
  m.triangle(nx, ny, pz, 1, 2, 0.9);
  m.triangle(ny, px, pz, 1, 2, -0.2);
  m.triangle(py, px, nz, 1, 2, -0.5);
  m.triangle(nx, py, nz, 1, 2, 0.1);
  m.triangle(ny, nx, nz, 1, 2, 0.7);
  m.triangle(px, ny, nz, 1, 2, -0.1);
  for (int r = 0; r < rows; ++r)
    for (int i = 0; i < 8; ++i) {
      const double y0 = -3.0 + 0.75 * i, x0 = 1.0 + 0.2 * r;
      m.quad(P(x0, y0, 0.01 * r), P(x0 + 0.2, y0, 0.01 * r), P(x0 + 0.2, y0 + 0.75, 0.01 * (r + 1)),
             P(x0, y0 + 0.75, 0.01 * (r + 1)), 1, 0, 0, 0.0, lift / (1.0 + r));
    }
  return m.snapshot(step, time);
}

/// A 160 x 90 frame: a sky-blue gradient with a dark bar whose length grows with `progress`.
void write_frame(const fs::path& path, double progress) {
  const int w = 160, h = 90;
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t at = (static_cast<std::size_t>(y) * w + x) * 3;
      const bool bar = y > 40 && y < 50 && x > 10 && x < 10 + static_cast<int>(140 * progress);
      rgb[at] = static_cast<std::uint8_t>(bar ? 30 : 200 - y);
      rgb[at + 1] = static_cast<std::uint8_t>(bar ? 60 : 220 - y / 2);
      rgb[at + 2] = static_cast<std::uint8_t>(bar ? 110 : 250);
    }
  write_png_file(path.string(), w, h, rgb);
}

snapshot::RunInfo base_info(const std::string& name, const std::string& description) {
  snapshot::RunInfo info;
  info.case_name = name;
  info.case_description = description;
  info.case_file = "cases/" + name + ".yaml";
  info.upanel_version = kFixtureVersion;
  info.git_revision = "abc1234";
  info.started_utc = kFixtureStarted;
  info.machine = "Linux x86_64, 2 cores";
  info.threads = 2;
  return info;
}

}  // namespace

void write_unsteady_fixture(const std::string& directory, const SyntheticRunOptions& o) {
  snapshot::RunInfo info = base_info(o.name, o.description);
  info.case_yaml = "name: " + o.name + "\ndescription: \"" + o.description +
                   "\"\nfreestream: {speed: 1, alpha_deg: 5}\n"
                   "time: {dt: " +
                   format_exact(o.dt) + ", steps: " + std::to_string(o.steps) +
                   ", start: impulsive}\n"
                   "bodies:\n  - name: aircraft\n    components: [wing, tail]\n  - name: balloon\n";
  info.bodies = {
      {{"name", "aircraft"},
       {"panels", "40"},
       {"trailing_edge_segments", "12"},
       {"components", "wing (32), tail (8)"},
       {"reference_area", "6"},
       {"reference_chord", "1"},
       {"reference_span", "6"},
       {"reference_velocity", "kinematic"},
       {"density", "1.225"},
       {"surface_area", "13.2"},
       {"volume", "0"}},
      {{"name", "balloon"},
       {"panels", "8"},
       {"trailing_edge_segments", "0"},
       {"components", "balloon (8)"},
       {"reference_area", "2.01062"},
       {"reference_chord", "1.6"},
       {"reference_span", "1.6"},
       {"reference_velocity", "1"},
       {"density", "1.225"},
       {"surface_area", "4.43405"},
       {"volume", "0.341333"}},
  };
  std::vector<std::string> names;
  for (const char* owner : {"aircraft", "aircraft.wing", "aircraft.tail", "balloon"})
    for (const std::string& c : kCoefficients) names.push_back(std::string(owner) + "." + c);
  snapshot::RunDirectoryWriter writer(directory, info, names);

  const fs::path dir(directory);
  if (o.frames) fs::create_directories(dir / "frames");
  int rows = 0;
  for (int k = 1; k <= o.steps; ++k) {
    const double t = k * o.dt, s = 2.0 * t;
    const double wing_cl = 0.40 * o.lift_scale * phi(s), tail_cl = 0.05 * o.lift_scale * phi(s);
    const double wing_cd = 0.006 + 0.02 / (1.0 + s), tail_cd = 0.001 + 0.002 / (1.0 + s);
    const double wing_cm = -0.02 * phi(s), tail_cm = -0.08 * phi(s);
    const double roundoff = 1e-17 * ((k % 3) - 1);
    std::vector<double> loads;
    for (const std::vector<double>& part :
         {coefficients(wing_cl + tail_cl, wing_cd + tail_cd, wing_cm + tail_cm, roundoff),
          coefficients(wing_cl, wing_cd, wing_cm, roundoff), coefficients(tail_cl, tail_cd, tail_cm, roundoff),
          coefficients(0.02 * t / (1.0 + t * t), 0.001 / (1.0 + t), 0.004 * t / (1.0 + t), 0.0)})
      loads.insert(loads.end(), part.begin(), part.end());
    rows = k;
    const bool snapshot = k % o.snapshot_every == 0 || k == 1 || k == o.steps;
    if (snapshot) {
      writer.write_step(flyby_snapshot(k, t, rows, wing_cl), loads);
      if (o.frames) {
        char name[32];
        std::snprintf(name, sizeof name, "step_%06d.png", k);
        write_frame(dir / "frames" / name, static_cast<double>(k) / o.steps);
      }
    } else {
      writer.write_loads(t, loads);
    }
    const std::string time = format_exact(t), step = std::to_string(k);
    if (o.sections) {
      // The wing (8 strips, span 6 m) and the tail (4 strips, span 2 m) of one body, the
      // layout of sections.csv since it names components; the steady fixture keeps the older one.
      std::vector<std::vector<std::string>> strips;
      for (int i = 0; i < 12; ++i) {
        const bool tail = i >= 8;
        const double half = tail ? 1.0 : 3.0;
        const double y = -half + (tail ? 0.5 * (i - 8 + 0.5) : 0.75 * (i + 0.5)), eta = y / half;
        const double shape = std::sqrt(1.0 - eta * eta) * 1.2732395447351628 * (tail ? 0.25 : 1.0);  // 4/pi
        strips.push_back({step, time, "aircraft", tail ? "tail" : "wing", std::to_string(i), format_exact(y),
                          format_exact(eta), format_exact(y), tail ? "0.5" : "1", format_exact(wing_cl * shape),
                          format_exact(wing_cd * shape), format_exact(wing_cm * shape)});
      }
      writer.append_table("sections.csv",
                          {"step", "time", "body", "component", "strip", "span", "eta", "y", "chord", "Cl", "Cd", "Cm"},
                          strips);
    }
    if (k == o.steps) {
      // Chordwise Cp of the wing's root and mid-span strips at the last step: a flat-plate-like
      // suction peak at the leading edge, 4 panels a side.
      std::vector<snapshot::ChordwiseRow> chord;
      for (const auto& [strip, station, eta] : {std::tuple{4, 0.0, 0.125}, std::tuple{6, 0.5, 0.625}})
        for (const char* side : {"upper", "lower"})
          for (int i = 0; i < 4; ++i) {
            const double x = 0.125 + 0.25 * i;
            const double load = wing_cl * (1.0 - eta * eta) * (1.0 - x) / (0.25 + x);
            chord.push_back({k, t, "aircraft", "wing", strip, station, eta, side, x,
                             std::string(side) == "upper" ? -0.5 * load : 0.25 * load});
          }
      snapshot::append_chordwise(writer, chord);
      // A cut along the top of the body at the last step: -Cp = 0.5 lift_scale (1 - s^2).
      std::vector<snapshot::CutRow> cut;
      for (int i = 0; i < 9; ++i) {
        const double along = -1.0 + 0.25 * i;
        cut.push_back({k, t, "top", "aircraft", 10 + i, along, along + 1.0, 0.0, 0.1,
                       -0.5 * o.lift_scale * (1.0 - along * along)});
      }
      snapshot::append_cuts(writer, cut);
    }
    {
      // What each step cost: GMRES (the bodies move relative to each other), a wake growing by
      // 12 panels a step, and a rollup that grows with it.
      snapshot::StepRow cost;
      cost.step = k;
      cost.time = t;
      cost.wake_panels = 12 * k;
      cost.solver = "gmres";
      cost.iterations = 4 + k % 3;
      cost.residual = 1e-9 / (1.0 + k);
      cost.phase_seconds.assign(snapshot::step_phases().size(), 0.0);
      cost.phase_seconds[3] = 0.001 * k;  // wake_influence
      cost.phase_seconds[4] = 0.004;      // solve
      cost.phase_seconds[5] = 0.002 * k;  // rollup
      cost.seconds = 0.005 + 0.003 * k;
      snapshot::append_step(writer, cost);
    }
    if (o.flight) {
      const double total = o.steps * o.dt;
      snapshot::FlightRow f;
      f.step = k;
      f.time = t;
      f.body = "aircraft";
      f.position = Eigen::Vector3d(-10.0 * t, 0.0, 1.0 - 0.5 * t * t);
      f.velocity = Eigen::Vector3d(-10.0, 0.0, -t);
      f.rates = Eigen::Vector3d(0.1 / (1.0 + t), 0.0, 0.0);
      f.euler_deg = Eigen::Vector3d(10.0 * t / (1.0 + t), 8.0 * t * (total - t) / (total * total), 0.0);
      f.load_factor = Eigen::Vector3d(-0.05, 0.01 * t, k == 1 ? 50.0 : 1.0 + t / (1.0 + t));
      f.force = 40.0 * f.load_factor;
      f.coupled = k > 1;
      snapshot::append_flight(writer, {f});
    }
    if (o.probes)
      writer.append_table("probes.csv", {"time", "wing_root_upper.Cp", "balloon_top.Cp"},
                          {{time, format_exact(-1.2 * wing_cl / 0.4), format_exact(-0.5 + 0.1 * t / (1.0 + t))}});
  }

  if (o.validation) {
    // The reference curve ships next to validation.json, so the run directory stays complete.
    fs::copy_file(testing::wagner_csv(), dir / "wagner.csv", fs::copy_options::overwrite_existing);
    const double cl_end = 0.40 * o.lift_scale * phi(2.0 * o.steps * o.dt);
    write_text(
        dir / "validation.json",
        "{\n  \"schema_version\": 1,\n  \"checks\": [\n"
        "    {\"name\": \"Lift at the last step\", \"quantity\": \"aircraft.wing.CL\", \"expected\": 0.4, "
        "\"measured\": " +
            format_exact(cl_end) +
            ", \"error_kind\": \"relative\", \"tolerance\": 0.5, \"source\": \"steady solve on the same mesh\"},\n"
            "    {\"name\": \"Kelvin's theorem\", \"quantity\": \"total circulation\", \"unit\": \"m^2/s\", "
            "\"expected\": 0, "
            "\"measured\": 2.5e-13, \"tolerance\": 1e-9},\n"
            "    {\"name\": \"Induced drag vs Trefftz plane\", \"quantity\": \"aircraft.CD\", \"expected\": 0.0084, "
            "\"measured\": 0.0091, \"error_kind\": \"relative\", \"tolerance\": 0.05}\n  ],\n"
            "  \"curves\": [\n"
            "    {\"name\": \"Lift growth after the impulsive start\", \"x_label\": \"s = 2 U t / c [half-chords]\", "
            "\"y_label\": \"CL(t) / CL(\u221e) [\u2013]\", \"reference_label\": \"Wagner \u03c6(s), exact\", "
            "\"measured_label\": \"wing CL / 0.4\", \"source\": \"Garrick, NACA Report 629 (1938)\", "
            "\"csv\": \"wagner.csv\", \"x_column\": \"s\", \"y_column\": \"phi\", \"against\": \"aircraft.wing.CL\", "
            "\"x_scale\": 2, \"y_scale\": 2.5},\n"
            "    {\"name\": \"Balloon lift\", \"x_label\": \"t [s]\", \"y_label\": \"CL [\u2013]\", "
            "\"reference_label\": \"slender-body estimate\", \"x\": [0, 1, 2], \"y\": [0, 0.01, 0.008], "
            "\"against\": \"balloon.CL\"}\n  ]\n}\n");
  }

  snapshot::RunSummary summary;
  summary.status = o.status;
  summary.message = o.message;
  summary.steps_completed = o.steps;
  summary.body_panels = 48;
  summary.wake_panels = 8 * rows;
  summary.wall_seconds = 12.5;
  summary.phase_seconds = {{"assembly", 0.5}, {"factorisation", 0.25}, {"solve", 1.5},  {"wake_influence", 3.0},
                           {"rollup", 6.0},   {"pressure", 0.75},      {"output", 0.25}};
  summary.diagnostics = {{"solve.factorisations", 1.0},
                         {"kelvin.max_relative_error", 2.5e-15},
                         {"wake.core_radius", 0.001},
                         {"aircraft.CDi_trefftz", 0.0084}};
  writer.finish(summary);
  if (o.frames) snapshot::record_products(directory, {{"frames", "frames"}});
}

void write_steady_fixture(const std::string& directory) {
  snapshot::RunInfo info =
      base_info("wing_and_sphere", "Rectangular wing above a sphere, steady (synthetic report fixture)");
  info.case_yaml =
      "name: wing_and_sphere\nfreestream: {speed: 30, alpha_deg: 5}\nbodies:\n  - name: wing\n  - name: sphere\n";
  info.bodies = {
      {{"name", "wing"},
       {"panels", "32"},
       {"trailing_edge_segments", "8"},
       {"components", "wing (32)"},
       {"reference_area", "6"},
       {"reference_chord", "1"},
       {"reference_span", "6"},
       {"reference_velocity", "kinematic"},
       {"density", "1.225"},
       {"surface_area", "12.4"},
       {"volume", "0.49"}},
      {{"name", "sphere"},
       {"panels", "8"},
       {"trailing_edge_segments", "0"},
       {"components", "sphere (8)"},
       {"reference_area", "3.14159"},
       {"reference_chord", "2"},
       {"reference_span", "2"},
       {"reference_velocity", "kinematic"},
       {"density", "1.225"},
       {"surface_area", "12.5664"},
       {"volume", "4.18879"}},
  };
  std::vector<std::string> names;
  for (const char* owner : {"wing", "sphere"})
    for (const std::string& c : kCoefficients) names.push_back(std::string(owner) + "." + c);
  snapshot::RunDirectoryWriter writer(directory, info, names);
  std::vector<double> loads = coefficients(0.39633, 0.00731, 0.00274, 3e-15);
  const std::vector<double> sphere = coefficients(1e-6, -2e-7, 0.0, 1e-16);
  loads.insert(loads.end(), sphere.begin(), sphere.end());
  MeshBuilder m;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 4; ++j)
      m.quad(Eigen::Vector3d(0.25 * j, -3.0 + 0.75 * i, 0), Eigen::Vector3d(0.25 * (j + 1), -3.0 + 0.75 * i, 0),
             Eigen::Vector3d(0.25 * (j + 1), -2.25 + 0.75 * i, 0), Eigen::Vector3d(0.25 * j, -2.25 + 0.75 * i, 0), 0, 0,
             0, -0.8 + 0.2 * j, 0.0);
  snapshot::Snapshot s = m.snapshot(0, 0.0);
  s.body_names = {"wing", "sphere"};
  s.component_names = {"wing.wing", "sphere.sphere"};
  writer.write_step(s, loads);
  std::vector<std::vector<std::string>> strips;
  for (int i = 0; i < 8; ++i) {
    const double y = -3.0 + 0.75 * (i + 0.5), eta = y / 3.0;
    strips.push_back({"0", "0", "wing", std::to_string(i), format_exact(y), "1",
                      format_exact(0.5 * std::sqrt(1.0 - eta * eta)), "0.006", "-0.001"});
  }
  writer.append_table("sections.csv", {"step", "time", "body", "strip", "y", "chord", "Cl", "Cd", "Cm"}, strips);
  writer.append_table("probes.csv", {"time", "wing_root_upper.Cp", "sphere_equator.Cp"}, {{"0", "-1.05", "-1.25"}});
  snapshot::RunSummary summary;
  summary.steps_completed = 1;
  summary.body_panels = 40;
  summary.wake_panels = 8;
  summary.wall_seconds = 1.0625;
  summary.phase_seconds = {{"assembly", 0.125}, {"factorisation", 0.875}, {"solve", 0.03125}};
  summary.diagnostics = {
      {"solve.factorisations", 1.0}, {"wing.CDi_trefftz", 0.008438}, {"kelvin.max_relative_error", 0.0}};
  writer.finish(summary);
}

}  // namespace upanel::testing
