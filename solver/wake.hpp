// Free wakes: rows of doublet panels shed from trailing edges, their geometry and strengths.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "solver/geometry/mesh.hpp"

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

}  // namespace upanel::solver
