// Plain value types the solver hands to observers and the run directory stores.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace upanel::snapshot {

/// Kind of a panel in a snapshot.
enum class PanelKind : int { Body = 0, Wake = 1 };

/// The steps at whose placement the parts of the body system that a run reuses from step to
/// step were built (solver/linear_system.hpp): a resumed run rebuilds them from the same
/// placements, so that its solves repeat the uninterrupted run's bit for bit. -1: not recorded
/// (a snapshot written before this was stored, or of no solve); such a run rebuilds them at
/// its first resumed step.
struct BodySystemSteps {
  int body_influence = -1;                 ///< the body-on-body influence C, B
  int system = -1;                         ///< the system matrix A: that C plus the wake rows folded at this step
  int preconditioner_body_influence = -1;  ///< the matrix the GMRES preconditioner factorises:
  int preconditioner_system = -1;          ///< built the same way from these two steps
  int lu_current = 0;                      ///< 1 when the dense LU of A is current (else GMRES)
  int factorisations = 0;                  ///< dense factorisations so far

  [[nodiscard]] bool recorded() const { return body_influence >= 0 && system >= 0; }
};

/// The state of the whole flow at one time step, world frame. Body and wake panels share one
/// vertex and face list (as in the .vtp file); per-panel arrays have one row per face.
struct Snapshot {
  int step = 0;                  ///< time step index (0 for a steady solve)
  double time = 0.0;             ///< [s]
  Eigen::MatrixX3d vertices;     ///< #V×3 [m], world frame
  Eigen::MatrixX4i faces;        ///< #F×4 vertex indices, column 3 == -1 for triangles
  Eigen::VectorXi kind;          ///< #F PanelKind as int
  Eigen::VectorXi body_id;       ///< #F index into body_names
  Eigen::VectorXi component_id;  ///< #F index into component_names (global over all bodies)
  Eigen::VectorXd mu;            ///< #F doublet strength [m^2/s] (= perturbation potential jump)
  Eigen::VectorXd sigma;         ///< #F source strength [m/s] (0 on wake panels)
  Eigen::VectorXd cp;            ///< #F pressure coefficient (0 on wake panels)
  Eigen::MatrixX3d velocity;     ///< #F×3 [m/s] fluid velocity relative to the panel, world frame (0 on wakes)
  std::vector<std::string> body_names;
  std::vector<std::string> component_names;  ///< "body.component"
  BodySystemSteps body_system;               ///< for a resumed run

  [[nodiscard]] int num_faces() const { return static_cast<int>(faces.rows()); }
};

/// How a run ended. Collision: two bodies overlap at a time step (their prescribed motions
/// bring them together), a fault of the case rather than of the numerics; the steps before it
/// are written, the overlapping one is not. OutOfMemory: an allocation failed part-way; the
/// steps before it are written.
enum class RunStatus { Completed, NumericalFailure, Interrupted, Collision, OutOfMemory };

/// Text form used in manifest.json: "completed", "numerical_failure", "interrupted",
/// "collision", "out_of_memory".
[[nodiscard]] std::string to_string(RunStatus status);
/// Inverse of to_string; throws std::invalid_argument for unknown text.
[[nodiscard]] RunStatus run_status_from_string(const std::string& text);

/// What happened over a run: status, counts and where the time went.
struct RunSummary {
  RunStatus status = RunStatus::Completed;
  std::string message;  ///< "" when completed; else what happened at which step and body
  int steps_completed = 0;
  int body_panels = 0;
  int wake_panels = 0;  ///< at the last step
  double wall_seconds = 0.0;
  std::map<std::string, double> phase_seconds;  ///< e.g. "assembly", "solve", "loads", "output"
  std::map<std::string, double> diagnostics;    ///< e.g. "trefftz.wing.CDi", "solve.residual"
};

/// The column layout of loads.csv: "time" then one column per name ("BODY.COEF" or
/// "BODY.COMPONENT.COEF").
struct LoadsTable {
  std::vector<std::string> names;         ///< column names after "time"
  std::vector<double> time;               ///< [s], one per row
  std::vector<std::vector<double>> rows;  ///< rows[i].size() == names.size()
};

}  // namespace upanel::snapshot
