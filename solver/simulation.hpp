// The simulation driver: builds bodies from a case, steps in time, feeds observers.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solver/geometry/mesh.hpp"
#include "solver/kinematics.hpp"
#include "solver/run_estimate.hpp"
#include "solver/simulation_input.hpp"
#include "solver/snapshot/snapshot.hpp"
#include "solver/snapshot/tables.hpp"

namespace upanel::solver {

/// Everything one solved time step produced.
/// What one step cost and how its linear solve went (steps.csv).
struct StepCost {
  double seconds = 0.0;                         ///< wall time of the step, output excluded
  std::map<std::string, double> phase_seconds;  ///< the step's share of RunSummary::phase_seconds
  bool iterative = false;                       ///< GMRES (else the dense LU)
  int iterations = 0;                           ///< GMRES iterations (0 for the LU)
  double residual = 0.0;                        ///< |A mu - b| / |b|
  int wake_panels = 0;                          ///< after the step
};

struct StepResult {
  snapshot::Snapshot snapshot;                    ///< bodies and wakes, world frame
  std::vector<double> loads;                      ///< in load_names() order
  std::vector<snapshot::SectionRow> sections;     ///< when input.section_loads, in the body's wind axes
  std::vector<double> probes;                     ///< Cp at each input.probes entry
  std::vector<snapshot::ChordwiseRow> chordwise;  ///< at the steps input.chordwise asks for
  std::vector<snapshot::CutRow> cuts;             ///< at the steps each input.cuts entry asks for
  std::vector<snapshot::FlightRow> flight;        ///< one per free body (BodySpec::free)
  /// Seconds of this step spent on work a run does once, not every step: the first assembly
  /// and every factorisation (a progress display leaves them out of its rate).
  double one_time_seconds = 0.0;
  /// Seconds of this step spent on the wake's sums (its influence on the bodies, its rollup):
  /// the part of a step that grows with the wake.
  double wake_seconds = 0.0;
  StepCost cost;
};

/// Receives plain values as the run proceeds; the app wires run-directory writers and
/// progress display to it. The solver itself never prints or writes files.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// Called once before the first step.
  virtual void on_start(const std::vector<std::string>& load_names, int total_steps) {
    (void)load_names;
    (void)total_steps;
  }
  /// Called when a part of the run that is not a step begins, `what` saying what it does
  /// ("assembling and factorising the body system (3030 panels)").
  virtual void on_phase(const std::string& what) { (void)what; }
  /// Called after every solved step.
  virtual void on_step(const StepResult& result) = 0;
};

/// What `upanel check` prints about a body.
struct BodyInfo {
  std::string name;
  int panels = 0;
  int trailing_edge_segments = 0;
  std::vector<std::string> components;
  std::vector<int> component_panels;
  ReferenceValues reference;
  double surface_area = 0.0;  ///< [m^2]
  double volume = 0.0;        ///< [m^3]
};

/// Where a probe landed: the panel whose centre (mean of its corners) is nearest the requested point.
struct ProbePlacement {
  int body = 0;                           ///< index in input().bodies
  int panel = 0;                          ///< panel index within that body
  double distance = 0.0;                  ///< [m] from the requested point to the centre
  Eigen::Vector3d centre{0.0, 0.0, 0.0};  ///< [m] body frame
};

class Simulation {
 public:
  /// Builds and checks every body mesh; throws InputError for invalid geometry.
  explicit Simulation(SimulationInput spec);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  [[nodiscard]] const SimulationInput& input() const { return spec_; }
  [[nodiscard]] const std::vector<BodyInfo>& bodies() const { return info_; }
  [[nodiscard]] int total_panels() const { return total_panels_; }
  /// Each body's panel mesh as built (body frame), in input().bodies order.
  [[nodiscard]] const std::vector<geometry::PanelMesh>& body_meshes() const { return meshes_; }
  /// Column names of the loads: "BODY.COEF", "BODY.COMPONENT.COEF" for multi-component
  /// bodies, plus "BODY.CT", "BODY.CQ" for spinning bodies (rotors).
  [[nodiscard]] const std::vector<std::string>& load_names() const { return load_names_; }
  /// Advice about the case that is not an error (e.g. a time step far too large or too small
  /// for the panel size), one sentence each with the numbers and the reason.
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }
  /// Where each input().probes entry landed, in that order.
  [[nodiscard]] const std::vector<ProbePlacement>& probe_placements() const { return probes_; }
  /// The vortex-core radius the wakes use [m] (WakeOptions::core_radius, its default resolved).
  [[nodiscard]] double core_radius() const;
  /// The sizes this run's cost follows, with one dense assembly pair timed on this machine
  /// (about 0.05 s of work); for estimate_run.
  [[nodiscard]] RunShape run_shape(int snapshot_every, bool steady_normalisation) const;
  /// Steps the run will report (1 for a steady solve; steps or steps + 1 with a steady start).
  [[nodiscard]] int total_steps() const;

  /// Runs the case and reports every step to the observers. Numerical trouble, or bodies
  /// overlapping at a step (OverlapWatch: status Collision, that step not reported), ends the
  /// run with a status in the summary; steps reported before it stay valid.
  snapshot::RunSummary run(const std::vector<StepObserver*>& observers);

  /// Makes the next run() continue after `last`, a complete snapshot this case wrote (upanel
  /// run --resume): body and wake strengths and the wake geometry are taken from it, so the
  /// continuation computes what an uninterrupted run would. Throws InputError when the
  /// snapshot does not fit this case (bodies, panel counts, wake layout).
  /// `flight`: the flight.csv rows of the run up to that snapshot's step, which carry the state
  /// of its free bodies (and the poses the body system was built at); required when the case
  /// has free bodies.
  void restore(const snapshot::Snapshot& last, std::vector<snapshot::FlightRow> flight = {});
  /// Whether a body of the case flies freely (BodySpec::free).
  [[nodiscard]] bool has_free_bodies() const;
  /// The apparent mass of free body `b` (index in input().bodies) the coupling corrects for:
  /// translation [kg] and rotation [kg m^2] blocks about its CG, body axes; zero when the body is
  /// not free or the correction is off.
  [[nodiscard]] std::pair<Eigen::Matrix3d, Eigen::Matrix3d> apparent_mass(int b) const;

  struct State;  ///< bodies, wakes and the solution between steps (defined in simulation.cpp)

 private:
  SimulationInput spec_;
  std::vector<BodyInfo> info_;
  std::vector<geometry::PanelMesh> meshes_;
  std::vector<std::string> load_names_;
  std::vector<std::string> warnings_;
  std::vector<ProbePlacement> probes_;
  int total_panels_ = 0;
  std::unique_ptr<State> state_;
};

}  // namespace upanel::solver
