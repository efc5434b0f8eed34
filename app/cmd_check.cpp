// `upanel check`: validate a case and print the whole set-up it describes (bodies, motion, time,
// wake, probes, outputs) and what the run will cost, without solving.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/render_commands.hpp"
#include "app/run_info.hpp"
#include "app/validation.hpp"
#include "common/errors.hpp"
#include "common/text.hpp"
#include "solver/case_file/case_parser.hpp"
#include "solver/case_file/enum_names.hpp"
#include "solver/overlap.hpp"
#include "solver/run_estimate.hpp"
#include "solver/simulation.hpp"
#include "solver/snapshot/ownership.hpp"

namespace upanel::app {

namespace {

std::string vec(const Eigen::Vector3d& v, int digits = 6) {
  return fmt::format("({}, {}, {})", format_sig(v.x(), digits), format_sig(v.y(), digits), format_sig(v.z(), digits));
}

/// "1.2 GB", "340 MB", "12 kB".
std::string bytes(double b) {
  if (b >= 1e9) return format_sig(b / 1e9, 3) + " GB";
  if (b >= 1e6) return format_sig(b / 1e6, 3) + " MB";
  return format_sig(b / 1e3, 3) + " kB";
}

void print_motion(const solver::MotionSpec& m, const std::string& parent, bool free) {
  const std::string frame = parent.empty() ? "" : " (in the frame of '" + parent + "')";
  if (!m.path.empty()) {
    fmt::print("    motion: path of {} rows from t = {} to {} s{}{}\n", m.path.size(), format_sig(m.path.front().time),
               format_sig(m.path.back().time), m.path_file.empty() ? "" : ", " + m.path_file, frame);
  } else {
    fmt::print("    motion: {}velocity {} m/s{}\n", free ? "initial " : "", vec(m.velocity), frame);
  }
  if (m.rotation_rate_deg_s != 0.0)
    fmt::print("            rotation {} deg/s ({} rpm) about {} through {} m (body frame)\n",
               format_sig(m.rotation_rate_deg_s), format_sig(m.rotation_rate_deg_s / 6.0), vec(m.rotation_axis),
               vec(m.rotation_point));
  for (const solver::Oscillation& o : m.oscillations) {
    if (o.kind == solver::Oscillation::Kind::Heave)
      fmt::print("            heave {} m along {}, {} Hz, phase {} deg\n", format_sig(o.amplitude), vec(o.direction),
                 format_sig(o.frequency_hz), format_sig(o.phase_deg));
    else
      fmt::print("            pitch {} deg about {} through {} m, {} Hz, phase {} deg\n", format_sig(o.amplitude),
                 vec(o.direction), vec(o.point), format_sig(o.frequency_hz), format_sig(o.phase_deg));
  }
}

void print_free(const solver::FreeFlightSpec& f, const std::pair<Eigen::Matrix3d, Eigen::Matrix3d>& apparent) {
  if (!f.enabled) return;
  std::string dof;
  int count = 0;
  const char* names[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int k = 0; k < 6; ++k)
    if (k < 3 ? f.translation[static_cast<std::size_t>(k)] : f.rotation[static_cast<std::size_t>(k - 3)]) {
      dof += std::string(dof.empty() ? "" : ", ") + names[k];
      ++count;
    }
  fmt::print("            free flight in {}: mass {} kg, CG {} m (body frame), gravity {} m/s^2\n",
             count == 6 ? std::string("all six degrees of freedom") : dof, format_sig(f.mass), vec(f.cg),
             format_sig(f.gravity));
  fmt::print("            inertia about the CG (Ixx, Iyy, Izz) {} kg m^2, products (Ixy, Ixz, Iyz) {} kg m^2\n",
             vec(f.inertia.diagonal()), vec(Eigen::Vector3d(-f.inertia(0, 1), -f.inertia(0, 2), -f.inertia(1, 2))));
  fmt::print("            initial rates (p, q, r) {} deg/s\n", vec(f.rates * (180.0 / M_PI)));
  if (f.thrust_force.squaredNorm() > 0.0 || f.thrust_moment.squaredNorm() > 0.0)
    fmt::print("            thrust {} N, moment {} N m (body axes)\n", vec(f.thrust_force), vec(f.thrust_moment));
  if (f.apparent_mass)
    fmt::print("            apparent mass of the air (diagonal, about the CG) {} kg, {} kg m^2 (coupling correction)\n",
               vec(apparent.first.diagonal(), 3), vec(apparent.second.diagonal(), 3));
  else
    fmt::print("            apparent-mass correction off\n");
}

void print_time(const solver::TimeSpec& t) {
  if (!t.unsteady) {
    fmt::print("  time: steady (one solve with a fixed flat wake)\n");
    return;
  }
  fmt::print("  time: dt {} s, {} steps, end time {} s, {} start", format_sig(t.dt), t.steps,
             format_sig(t.dt * t.steps), case_file::word_of(case_file::kTimeStarts, t.start));
  if (t.start == solver::TimeSpec::Start::Steady) fmt::print(" ({} wake rows)", t.start_rows);
  fmt::print("\n");
  if (t.coupling.iterations > 0)
    fmt::print("        free-flight coupling sub-iterated: at most {} more solve(s) per step, to a change of {}\n",
               t.coupling.iterations, format_sig(t.coupling.tolerance, 3));
}

void print_wake(const solver::SimulationInput& in, int trailing_edges, double core_radius) {
  if (trailing_edges == 0) {
    fmt::print("  wake: none (no body has a trailing edge)\n");
    return;
  }
  if (!in.time.unsteady) {
    fmt::print("  wake: fixed and flat, {} reference spans long (a steady solve)\n",
               format_sig(in.solver.steady_wake_length));
    return;
  }
  const solver::WakeOptions& w = in.wake;
  fmt::print("  wake: {} rollup, {} core of radius {} m{}, shed fraction {}\n",
             case_file::word_of(case_file::kRollups, w.rollup), case_file::word_of(case_file::kCores, w.core),
             format_sig(core_radius),
             w.core_radius > 0.0 ? "" : " (0.001 x the chord of '" + in.bodies.front().name + "')",
             format_sig(w.shed_fraction));
  std::string rows = w.max_rows > 0 ? fmt::format("at most {} rows per sheet", w.max_rows) : "every row kept";
  if (w.merge_after > 0) rows += fmt::format(", rows older than {} merged in pairs", w.merge_after);
  fmt::print("        body influence {}, summation {}, {}\n",
             case_file::word_of(case_file::kBodyInfluences, w.body_influence),
             case_file::word_of(case_file::kSummations, w.summation), rows);
}

void print_estimate(const solver::RunEstimate& e, const solver::RunShape& s) {
  fmt::print("  estimate: {} body panels, {} wake panels at the end\n", e.body_panels, e.wake_panels);
  fmt::print("    memory: about {} ({} dense {} x {} matrices of {} each)\n", bytes(e.memory_bytes),
             format_sig(e.matrices, 2), e.body_panels, e.body_panels, bytes(e.matrix_bytes));
  fmt::print("    disk: about {} in {} snapshots\n", bytes(e.snapshot_bytes), e.snapshots);
  fmt::print("    time: about {} of solving ({} assembly and factorisation, {} stepping{})\n",
             describe_duration(e.setup_seconds + e.step_seconds), describe_duration(e.setup_seconds),
             describe_duration(e.step_seconds), s.relative_motion ? ", bodies moving relative to each other" : "");
  fmt::print(
      "          a rough guide: costs measured on the shipped cases, scaled by a timed sample of\n"
      "          the influence kernels ({} ns per panel pair here); the report and frames come after\n",
      format_sig(s.seconds_per_pair * 1e9, 2));
}

/// What `upanel run` will do with its run directory.
std::string describe_owner(const snapshot::DirectoryOwner& owner, const std::string& case_name) {
  using State = snapshot::DirectoryOwner::State;
  switch (owner.state) {
    case State::Absent: return "a new directory";
    case State::Empty: return "an empty directory";
    case State::Owned:
      return owner.case_name == case_name
                 ? "replaces the earlier run of this case"
                 : "the run directory of case '" + owner.case_name + "': `upanel run` replaces it only with --force";
    default: return "refused";
  }
}

}  // namespace

ExitCode cmd_check(const CheckOptions& options) {
  const case_file::CaseFile spec = case_file::load_case(options.case_file, options.overrides);
  const std::string dir = default_run_directory(spec);
  // A directory `upanel run` would refuse even with --force fails the check, as the run would.
  const snapshot::DirectoryOwner owner = snapshot::inspect_directory(dir);
  if (const std::string why = snapshot::claim_refusal(dir, owner, snapshot::DirectoryKind::Run, spec.name, true);
      !why.empty())
    throw InputError(InputProblem{
        options.case_file, 0, 0,
        spec.output.directory.empty() ? "output.directory (default " + dir + ")" : "output.directory", why});
  const solver::Simulation sim(spec.input);
  solver::require_no_overlap_at_start(sim.input(), sim.body_meshes());
  const bool steady_normalisation = normalises_by_steady_solve(spec);
  const solver::RunShape shape = sim.run_shape(spec.output.snapshot_every, steady_normalisation);
  const solver::RunEstimate estimate = solver::estimate_run(shape);
  solver::require_within_budget(estimate, options.case_file);
  if (spec.output.render.enabled) (void)case_render_views(spec.output.render, spec.output.render.video);
  const solver::SimulationInput& in = spec.input;
  fmt::print("case {}: OK\n", spec.name);
  if (!spec.description.empty()) fmt::print("  {}\n", spec.description);
  const Eigen::Vector3d& u = in.freestream;
  fmt::print("  freestream: {} m/s", vec(u));
  if (u.norm() > 0.0)
    fmt::print(" (speed {} m/s, alpha {} deg, beta {} deg)", format_sig(u.norm()),
               format_sig(std::atan2(u.z(), u.x()) * 180.0 / M_PI),
               format_sig(std::asin(std::clamp(-u.y() / u.norm(), -1.0, 1.0)) * 180.0 / M_PI));
  fmt::print("\n");
  print_time(in.time);
  for (std::size_t b = 0; b < sim.bodies().size(); ++b) {
    const solver::BodyInfo& info = sim.bodies()[b];
    const solver::BodySpec& body = in.bodies[b];
    fmt::print("  body {}: {} panels, {} trailing-edge segments, area {} m^2, volume {} m^3\n", info.name, info.panels,
               info.trailing_edge_segments, format_sig(info.surface_area), format_sig(info.volume));
    for (std::size_t c = 0; c < info.components.size(); ++c)
      fmt::print("    component {}: {} panels\n", info.components[c], info.component_panels[c]);
    fmt::print("    placement: position {} m, attitude {} deg{}\n", vec(body.placement.position),
               vec(body.placement.attitude_deg), body.parent.empty() ? "" : " relative to '" + body.parent + "'");
    print_motion(body.motion, body.parent, body.free.enabled);
    print_free(body.free, sim.apparent_mass(static_cast<int>(b)));
    fmt::print("    reference: {}\n", describe_reference(info.reference));
  }
  fmt::print("  total: {} panels\n", sim.total_panels());
  fmt::print("  solver: linear solver {}, far-field ratio {}\n",
             case_file::word_of(case_file::kLinearSolvers, in.solver.linear_solver),
             format_sig(in.solver.far_field_ratio));
  int trailing_edges = 0;
  for (const solver::BodyInfo& info : sim.bodies()) trailing_edges += info.trailing_edge_segments;
  print_wake(in, trailing_edges, sim.core_radius());
  for (std::size_t p = 0; p < in.probes.size(); ++p) {
    const solver::ProbePlacement& placed = sim.probe_placements()[p];
    fmt::print("  probe {} on {}: asked at {} m, panel {} (centre {} m, {} m away)\n", in.probes[p].name,
               in.probes[p].body, vec(in.probes[p].point), placed.panel, vec(placed.centre, 4),
               format_sig(placed.distance, 3));
  }
  const std::string snapshots =
      in.time.unsteady ? fmt::format("a snapshot every {} steps", spec.output.snapshot_every) : "one snapshot";
  fmt::print("  output: {} ({}), {}, section loads {}, report {}, render {}\n", dir, describe_owner(owner, spec.name),
             snapshots, in.section_loads ? "on" : "off", spec.output.report ? "on" : "off",
             spec.output.render.enabled ? (spec.output.render.video && in.time.unsteady ? "frames and video" : "frames")
                                        : "off");
  for (const case_file::ValidationSpec& v : spec.validation)
    fmt::print("  validation: '{}': {} against {} ({} rows){}\n", v.name, v.against, v.reference, v.reference_x.size(),
               v.normalise_by_steady ? ", normalised by a steady solve" : "");
  print_estimate(estimate, shape);
  for (const std::string& w : sim.warnings()) fmt::print("  warning: {}\n", w);
  std::fflush(stdout);
  return ExitCode::Ok;
}

}  // namespace upanel::app
