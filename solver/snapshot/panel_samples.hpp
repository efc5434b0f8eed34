// Panel areas and area-weighted samples of a snapshot's per-panel fields (colour ranges' input).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/colour_range.hpp"
#include "solver/snapshot/snapshot.hpp"

namespace upanel::snapshot {

/// Area of every face [m^2] (#F): the norm of its vector area, half the cross product of the
/// diagonals for a quad (also when it is not planar). 0 for a face with a vertex index out of
/// range.
[[nodiscard]] Eigen::VectorXd panel_areas(const Snapshot& snapshot);

/// `values` (#F) of the faces of `kind`, each weighted by its area; non-finite values are left
/// out. Throws std::invalid_argument when `values` does not have one row per face.
[[nodiscard]] std::vector<WeightedValue> area_weighted(const Snapshot& snapshot, const Eigen::VectorXd& values,
                                                       PanelKind kind);

}  // namespace upanel::snapshot
