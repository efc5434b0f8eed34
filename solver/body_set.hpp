// The bodies of a simulation: built once (mesh, stencil, surface locator, strips), then placed
// at each time step (global panel lists, kinematic velocity W and source strengths sigma).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "common/errors.hpp"
#include "solver/geometry/mesh.hpp"
#include "solver/kernels/panels.hpp"
#include "solver/kinematics.hpp"
#include "solver/simulation_input.hpp"
#include "solver/surface/surface.hpp"
#include "solver/surface_velocity.hpp"

namespace upanel::solver {

/// One spanwise strip of a wing, for section loads.
struct Strip {
  std::vector<int> panels;  ///< local panel indices
  int segment = -1;         ///< its trailing-edge segment
  int component = 0;        ///< the body's component it belongs to
  /// Spanwise station of the trailing-edge segment's midpoint in the component's own frame
  /// (its y: from the root of a blade, from the plane of symmetry of a wing) [m].
  double span = 0.0;
  /// span over the component's largest |y| (its tip): 2y/b of a wing, r/R of a rotor blade.
  double eta = 0.0;
};

/// A body as the simulation holds it: its spec (reference values resolved), its mesh in the body
/// frame, and where its panels, vertices and components sit in the global lists.
struct BodyRuntime {
  BodySpec spec;
  geometry::PanelMesh mesh;  ///< body frame
  SurfaceStencil stencil;
  int offset = 0;            ///< first panel in the global list
  int vertex_offset = 0;     ///< first vertex in the global list
  int component_offset = 0;  ///< first component in the global component list
  std::vector<Strip> strips;
  std::shared_ptr<const surface::SurfaceLocator> locator;  ///< AABB tree of the surface, body frame
  Eigen::Vector3d box_lo, box_hi;                          ///< bounding box of the surface, body frame [m]
};

/// Every body, and for the current time their placement: frames, the global vertex, face and
/// panel lists (world frame), the kinematic velocity relative to the undisturbed fluid and the
/// source strength of every panel.
struct BodySet {
  std::vector<BodyRuntime> bodies;
  int total_vertices = 0;
  int total_panels = 0;
  /// Global component id of every body panel (#N), fixed for the run: which wake panels act
  /// on a panel in potential form (its own component) and which in velocity form.
  Eigen::VectorXi panel_group;

  // The current placement (place()).
  std::vector<FrameState> states;
  Eigen::MatrixX3d vertices;   ///< #V×3 [m], world frame
  Eigen::MatrixX4i faces;      ///< #N×4 into vertices
  kernels::PanelSet panels;    ///< of vertices and faces
  Eigen::MatrixX3d kinematic;  ///< W: kinematic velocity relative to the undisturbed fluid, per panel [m/s]
  Eigen::VectorXd sigma;       ///< source strengths (paper eq. 12) [m/s]
  double speed_scale = 0.0;    ///< largest |W| seen so far [m/s]

  /// Builds every body of `bodies` (build_body); each body's reference values are resolved in
  /// place (a mesh body's from its surface). Problems of invalid geometry are collected in
  /// `problems` and the body left out.
  static BodySet build(std::vector<BodySpec>& bodies, std::vector<InputProblem>& problems);

  /// Places every body at time t (frames of `tree`), with W = frame velocity - `freestream`
  /// (paper eq. 3), sigma = W.n + transpiration (eq. 12) and the rotor-disk downwash.
  void place(double t, const KinematicTree& tree, const Eigen::Vector3d& freestream);

  [[nodiscard]] int num_panels() const { return panels.size(); }
};

}  // namespace upanel::solver
