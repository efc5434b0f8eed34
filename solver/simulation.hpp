// The simulation driver: builds bodies from a case, solves, computes loads, feeds observers.
#pragma once

#include <string>
#include <vector>

#include "solver/case_spec.hpp"
#include "solver/geometry/mesh.hpp"
#include "solver/kinematics.hpp"
#include "solver/snapshot/snapshot.hpp"
#include "solver/surface_velocity.hpp"

namespace upanel {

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
  /// Called after every solved step with its snapshot and loads (load_names() order).
  virtual void on_step(const Snapshot& snapshot, const std::vector<double>& loads) = 0;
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

class Simulation {
 public:
  /// Builds and checks every body mesh; throws InputError for invalid geometry.
  explicit Simulation(CaseSpec spec);

  [[nodiscard]] const CaseSpec& spec() const { return spec_; }
  [[nodiscard]] const std::vector<BodyInfo>& bodies() const { return info_; }
  [[nodiscard]] int total_panels() const { return total_panels_; }
  /// Column names of the loads: "BODY.COEF", and "BODY.COMPONENT.COEF" for multi-component bodies.
  [[nodiscard]] const std::vector<std::string>& load_names() const { return load_names_; }

  /// Runs the case (a steady solve: one step at t = 0) and reports to the observers.
  RunSummary run(const std::vector<StepObserver*>& observers);

 private:
  struct BodyRuntime {
    BodySpec spec;
    PanelMesh mesh;           ///< body frame
    SurfaceStencil stencil;
    int offset = 0;           ///< index of the first panel in the global panel list
  };
  CaseSpec spec_;
  std::vector<BodyRuntime> bodies_;
  std::vector<BodyInfo> info_;
  std::vector<std::string> load_names_;
  int total_panels_ = 0;
};

}  // namespace upanel
