// Bodies overlapping, at the start of a run and at every time step: a vertex of one body
// inside another's closed surface.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "solver/body_set.hpp"
#include "solver/kernels/panels.hpp"
#include "solver/kinematics.hpp"
#include "solver/simulation_input.hpp"

namespace upanel::solver {

/// A closed body surface in the world frame.
struct BodySurface {
  std::string name;
  Eigen::MatrixX3d vertices;  ///< #V×3 [m], world frame
  Eigen::MatrixX4i faces;     ///< #F×4, column 3 == -1 for triangles; closed and outward (check_mesh)
};

/// Options of the overlap test.
struct OverlapOptions {
  /// A tested vertex counts as inside a body when its winding number is below this (-1
  /// inside, 0 outside: halfway).
  double inside_winding = -0.5;
  /// Each vertex is tested a little inside its own body: moved against its vertex normal by
  /// this fraction of its body's bounding-box diagonal. Bodies that merely touch (vertices on
  /// the other's surface, shared faces) then pass, where the kernel's in-plane limit would
  /// count a point on a face as inside. 1e-6: far below any panel size, far above round-off.
  double inward_offset = 1e-6;
  /// Pairs where one body is the other's ancestor (rotor hub on a fuselage, flap in a wing)
  /// are attached by design and not checked; true checks them too.
  bool check_attached = false;
};

/// Where two bodies overlap: vertex `vertex` of body `inner` lies inside body `outer`.
struct Overlap {
  int inner = -1;                        ///< body index (case order) whose vertex is inside
  int outer = -1;                        ///< body index it is inside
  int vertex = -1;                       ///< vertex index of `inner` (its body mesh)
  Eigen::Vector3d point{0.0, 0.0, 0.0};  ///< [m] world position of the vertex
  double winding = 0.0;                  ///< winding number of the point about `outer`
};

/// Winding numbers of points about a closed surface: the sum over its panels of the unit
/// doublet potential (solver/kernels/influence.hpp), i.e. minus the solid angle over 4 pi: -1 inside,
/// 0 outside for outward normals. points #P×3 [m]; result #P.
[[nodiscard]] Eigen::VectorXd winding_numbers(const kernels::PanelSet& panels, const Eigen::MatrixX3d& points);

/// The first overlap among `bodies` (every vertex of each body inside the axis-aligned
/// bounding box of another is tested, moved inward by options.inward_offset, against that
/// body), or none. Vertices no face uses are not tested. `skip(a, b)` true: the
/// pair is not tested. Cost: (vertices inside the other's box) x (its panels) per pair.
[[nodiscard]] std::optional<Overlap> find_overlap(const std::vector<BodySurface>& bodies,
                                                  const std::vector<std::vector<bool>>& skip,
                                                  const OverlapOptions& options = {});

/// The bodies placed at t = 0: `meshes` (one per body of `input`, body frame, as the simulation
/// built them: Simulation::body_meshes) in the world frame of the kinematic tree at t = 0.
[[nodiscard]] std::vector<BodySurface> bodies_at_start(const SimulationInput& input,
                                                       const std::vector<geometry::PanelMesh>& meshes);

/// Throws InputError naming both bodies and the point when bodies of the case overlap at
/// t = 0 (pairs not related as ancestor and descendant, unless options.check_attached):
/// "bodies 'a' and 'b' overlap at t = 0: vertex 12 of 'a' at (x, y, z) m is inside 'b'".
/// `meshes` as for bodies_at_start, so the bodies are not built (nor remeshed) a second time.
void require_no_overlap_at_start(const SimulationInput& input, const std::vector<geometry::PanelMesh>& meshes,
                                 const OverlapOptions& options = {});

/// The run's account of an overlap found at a time step, naming both bodies, the time and
/// the step: "bodies 'small' and 'big' overlap at t = 0.42 s (step 21): vertex 12 of 'small'
/// at (x, y, z) m is inside 'big' (...)". `names` in case order.
[[nodiscard]] std::string describe_overlap(const Overlap& overlap, const std::vector<std::string>& names, double t,
                                           int step);

/// Checks the bodies of a run for overlap at every time step, at a cost far below a step's:
/// - pairs related as ancestor and descendant are skipped (as at t = 0, unless
///   options.check_attached);
/// - a pair whose relative pose has not changed since it was last found clear is clear
///   (bodies that do not move relative to each other are tested once);
/// - a pair whose world bounding boxes (the body-frame boxes, rotated) do not intersect is
///   clear;
/// - only the remaining pairs get find_overlap's winding-number test.
class OverlapWatch {
 public:
  /// `bodies` as built (body-frame meshes), `parents` of the kinematic tree (KinematicTree::parents).
  OverlapWatch(const BodySet& bodies, const std::vector<int>& parents, const OverlapOptions& options = {});

  /// The first overlap of the bodies as placed (BodySet::place: states and world vertices),
  /// or none. Pairs in case order, the lower index first.
  [[nodiscard]] std::optional<Overlap> check(const BodySet& placed);

  /// What the checks so far did with the pairs they looked at.
  struct Counts {
    long long unmoved = 0;         ///< pairs clear since their last test: same relative pose
    long long boxes_disjoint = 0;  ///< pairs clear by their bounding boxes
    long long tested = 0;          ///< pairs given the winding-number test
  };
  [[nodiscard]] const Counts& counts() const { return counts_; }

 private:
  struct Body {
    Eigen::Vector3d centre, half;  ///< body-frame bounding box of the mesh [m]
    double reach = 0.0;            ///< largest distance of a box corner from the body origin [m]
    double size = 0.0;             ///< box diagonal [m]
  };
  /// A pair's relative pose (the second body in the first's frame) when last found clear.
  struct Clear {
    bool known = false;
    Pose relative;
  };

  OverlapOptions options_;
  std::vector<Body> body_;
  std::vector<std::vector<bool>> skip_;
  std::vector<std::vector<Clear>> clear_;  ///< [a][b], a < b
  Counts counts_;
};

}  // namespace upanel::solver
