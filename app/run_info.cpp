// Version, machine and body facts for manifest.json and `upanel check`.
#include "app/run_info.hpp"

#include <omp.h>
#include <sys/utsname.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <thread>

#include "app/commands.hpp"
#include "common/text.hpp"

namespace upanel::app {

std::string version_string() {
  std::string v = std::string("upanel ") + UPANEL_VERSION;
  const std::string rev = git_revision();
  if (!rev.empty()) v += " (git " + rev + ")";
  return v;
}

namespace {

std::string machine() {
  utsname u{};
  std::string m = uname(&u) == 0 ? std::string(u.sysname) + " " + u.machine : "unknown";
  m += ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
  return m;
}

}  // namespace

std::string describe_reference(const solver::ReferenceValues& ref) {
  std::string s = "S=" + format_sig(ref.area) + " m^2, c=" + format_sig(ref.chord) + " m, b=" + format_sig(ref.span) +
                  " m, moment point (" + format_sig(ref.moment_point.x()) + ", " + format_sig(ref.moment_point.y()) +
                  ", " + format_sig(ref.moment_point.z()) +
                  ") m, V=" + (ref.velocity > 0 ? format_sig(ref.velocity) + " m/s" : std::string("kinematic")) +
                  ", rho=" + format_sig(ref.density) + " kg/m^3";
  return s;
}

snapshot::RunInfo make_run_info(const case_file::CaseFile& c, const solver::Simulation& sim) {
  snapshot::RunInfo info;
  info.case_name = c.name;
  info.case_description = c.description;
  info.case_file = c.source_file;
  info.case_yaml = c.resolved_yaml;
  info.upanel_version = UPANEL_VERSION;
  info.git_revision = git_revision();
  info.started_utc = utc_now();
  info.machine = machine();
  info.threads = omp_get_max_threads();
  for (std::size_t i = 0; i < sim.bodies().size(); ++i) {
    const solver::BodyInfo& b = sim.bodies()[i];
    std::vector<std::pair<std::string, std::string>> row;
    row.emplace_back("name", b.name);
    row.emplace_back("panels", std::to_string(b.panels));
    row.emplace_back("trailing_edge_segments", std::to_string(b.trailing_edge_segments));
    std::string comps;
    for (std::size_t k = 0; k < b.components.size(); ++k)
      comps += (k ? ", " : "") + b.components[k] + " (" + std::to_string(b.component_panels[k]) + ")";
    row.emplace_back("components", comps);
    row.emplace_back("reference_area", format_sig(b.reference.area));
    row.emplace_back("reference_chord", format_sig(b.reference.chord));
    row.emplace_back("reference_span", format_sig(b.reference.span));
    row.emplace_back("reference_velocity", b.reference.velocity > 0 ? format_sig(b.reference.velocity) : "kinematic");
    row.emplace_back("density", format_sig(b.reference.density));
    row.emplace_back("surface_area", format_sig(b.surface_area));
    row.emplace_back("volume", format_sig(b.volume));
    if (i < sim.input().bodies.size() && sim.input().bodies[i].trim.enabled) {
      // The pitch the trim found is the placement's (solver/trim.hpp applied it before the run).
      row.emplace_back("trim_target_cl", format_sig(sim.input().bodies[i].trim.target_cl));
      row.emplace_back("trim_alpha_deg", format_fixed(sim.input().bodies[i].placement.attitude_deg.y(), 6));
    }
    if (i < sim.input().bodies.size() && sim.input().bodies[i].motion.rotation_rate_deg_s != 0.0) {
      // What a report needs for the harmonics of a rotor's probes: the turn rate and the blades.
      row.emplace_back("rotation_hz", format_exact(std::abs(sim.input().bodies[i].motion.rotation_rate_deg_s) / 360.0));
      row.emplace_back("blades", std::to_string(b.components.size()));
    }
    info.bodies.push_back(row);
  }
  return info;
}

std::string default_run_directory(const case_file::CaseFile& c) {
  return c.output.directory.empty() ? "runs/" + c.name : c.output.directory;
}

}  // namespace upanel::app
