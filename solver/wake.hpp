// Free wakes: rows of doublet panels shed from trailing edges, their geometry and strengths, and
// the set of a simulation's wakes with the operations of a time step on them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <vector>

#include "solver/body_set.hpp"
#include "solver/geometry/mesh.hpp"
#include "solver/kernels/influence.hpp"
#include "solver/kernels/panels.hpp"
#include "solver/simulation_input.hpp"
#include "solver/snapshot/snapshot.hpp"

namespace upanel::solver {

/// The wake of one body: a grid of points, rows from the trailing edge downstream by
/// trailing-edge nodes, and one constant doublet strength per panel. Row 0 sits on the
/// trailing edge and moves with the body; every other row moves with the fluid. Panels
/// between rows r and r+1 carry mu[r]; mu[0] is the newest row, tied to the body by the Kutta
/// condition mu_wake = mu_upper - mu_lower (paper, after eq. 13). Once shed a strength never
/// changes, so each panel is a closed vortex ring and Kelvin's theorem (eq. 9) holds.
struct WakeSheet {
  int body = -1;                                  ///< index of the shedding body
  std::vector<int> node_vertex;                   ///< per node: body-mesh vertex index on the trailing edge
  std::vector<std::array<int, 2>> segment_nodes;  ///< per trailing-edge segment: its two nodes
  std::vector<int> upper, lower;                  ///< per segment: global panel index of the TE panels
  std::vector<int> component;                     ///< per segment: global component id (of the upper panel)
  std::vector<char> flip;                         ///< per segment: corner order reversed (normal to upper side)
  std::vector<Eigen::MatrixX3d> rows;             ///< rows[r]: #nodes×3 [m], world frame
  std::vector<Eigen::VectorXd> mu;                ///< mu[r]: #segments [m^2/s], rows.size() - 1 entries

  [[nodiscard]] int num_segments() const { return static_cast<int>(segment_nodes.size()); }
  [[nodiscard]] int num_nodes() const { return static_cast<int>(node_vertex.size()); }
  [[nodiscard]] int num_panel_rows() const { return static_cast<int>(mu.size()); }
};

/// Nodes and segments of a body's trailing edges (no rows yet). `panel_offset` is the
/// index of the body's first panel in the global panel list, `component_offset` likewise.
[[nodiscard]] WakeSheet make_wake_topology(const geometry::PanelMesh& mesh, int body, int panel_offset,
                                           int component_offset);

/// Flat lists of the wake panels of rows [first_row, last_row) (panel rows), appended to
/// `vertices` (world) / `faces` / `strengths`; `segment_of` gets each panel's segment index.
/// Panels are ordered row by row, segment by segment, so a reader can rebuild the sheet.
void append_wake_panels(const WakeSheet& sheet, int first_row, int last_row, std::vector<Eigen::Vector3d>& vertices,
                        std::vector<Eigen::Vector4i>& faces, std::vector<double>& strengths,
                        std::vector<int>* segment_of);

/// A PanelSet of panels given as point and corner lists (as append_wake_panels builds them).
[[nodiscard]] kernels::PanelSet panel_set_of(const std::vector<Eigen::Vector3d>& points,
                                             const std::vector<Eigen::Vector4i>& corners);

/// Wake panels flattened from several sheets (append_wake_panels, sheet by sheet).
struct WakePanels {
  std::vector<Eigen::Vector3d> vertices;  ///< [m], world frame
  std::vector<Eigen::Vector4i> faces;     ///< into vertices
  std::vector<double> mu;                 ///< [m^2/s]
  std::vector<int> segment;               ///< trailing-edge segment of each panel, within its sheet
  std::vector<int> sheet;                 ///< sheet index of each panel
  [[nodiscard]] bool empty() const { return faces.empty(); }
  [[nodiscard]] kernels::PanelSet panel_set() const { return panel_set_of(vertices, faces); }
};

/// Every wake of a simulation and what a time step needs of them beyond their geometry and
/// strengths: the velocities of their free points from the last rollup, the potential rate that
/// coarsening puts back, and how many rows were folded into the last solve.
class WakeSet {
 public:
  std::vector<WakeSheet> sheets;
  /// Velocity [m/s] of every free point (rows >= 1) at the end of the last step, per sheet:
  /// #((rows - 1) nodes)×3, row by row.
  std::vector<Eigen::MatrixX3d> velocity;
  /// Potential rate [m^2/s^2] per body panel that puts back the potential of rows dropped by
  /// wake.max_rows or merged by wake.merge_after this step where it was carried by mu (neither
  /// is a physical change of the flow).
  Eigen::VectorXd drop_rate;
  /// Rows folded into the system at the previous step (INT_MAX after a steady solve): rows that
  /// were folded then and are frozen now enter the potential rate as new rings.
  int prev_fold_rows = std::numeric_limits<int>::max();

  /// Sheds a new row at every trailing edge: row 0 follows the body, the new row 1 lies along
  /// the trailing-edge bisector, `shed_fraction` of the edge's travel in `dt` away (paper).
  void shed(const BodySet& bodies, double dt, double shed_fraction, const Eigen::Vector3d& freestream);
  /// The wake of a steady solution: straight along the relative wind, solver.steady_wake_length
  /// spans long; `unsteady_start` (the steady start of an unsteady run): a newest row along the
  /// bisector, then time.start_rows rows one step's travel apart, then one long row.
  void build_steady(const BodySet& bodies, const SimulationInput& input, bool unsteady_start);
  /// Moves every free point by dt times its velocity from the last rollup (paper eq. 14).
  void convect(double dt);
  /// Far-wake truncation (wake.max_rows) and merging (wake.merge_after) at step k, and the
  /// potential rate (drop_rate) that keeps mu's jump out of dPhi/dt; returns the merges left
  /// out next to a body.
  long long coarsen(int k, double dt, const BodySet& bodies, const WakeOptions& options,
                    const kernels::KernelOptions& kernel);
  /// Puts wake points that the rollup carried into a body back just outside it; returns how
  /// many were moved.
  long long keep_outside(const BodySet& bodies);
  /// Kutta condition: the newest fold_rows rows of every sheet take mu_upper - mu_lower.
  void apply_kutta(const Eigen::VectorXd& mu, int fold_rows);
  /// Largest relative violation of Kelvin's theorem over the strips (bound against shed).
  [[nodiscard]] double kelvin_error(const Eigen::VectorXd& mu) const;
  /// The panels of rows [first_row, last_row) of every sheet (last_row clamped to each).
  [[nodiscard]] WakePanels panels(int first_row, int last_row) const;
  /// The rows and strengths of every sheet from a snapshot this case wrote, whose first
  /// body_panels panels are the bodies'; throws InputError ("resume") when it does not fit.
  void restore(const snapshot::Snapshot& last, int body_panels);
};

}  // namespace upanel::solver
