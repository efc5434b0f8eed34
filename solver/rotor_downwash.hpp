// The paper's rotor-disk downwash on a body under a rotor: momentum theory for the induced
// velocity of the disk, added to the onset flow of the panels in the disk's stream tube.
#pragma once

#include <Eigen/Core>

#include "solver/kernels/panels.hpp"
#include "solver/kinematics.hpp"
#include "solver/simulation_input.hpp"

namespace upanel::solver {

/// Momentum-theory induced velocity of a rotor disk [m/s], world frame (DownwashSpec): v_i along
/// -axis for positive thrust. Forward flight (Glauert; Leishman, Principles of Helicopter
/// Aerodynamics, 2nd ed., eq. 2.123): lambda_i = CT / (2 sqrt(mu^2 + (lambda_c + lambda_i)^2)),
/// with mu the in-plane and lambda_c the axial (down through the disk) speed of the air relative
/// to the hub, both over Omega R; hover gives lambda_i = sqrt(CT / 2), i.e. v_i = sqrt(T/(2 rho A)).
/// `fs`: the frame of the body the disk is given in; `freestream` [m/s], world frame.
[[nodiscard]] Eigen::Vector3d momentum_downwash(const DownwashSpec& dw, const FrameState& fs,
                                                const Eigen::Vector3d& freestream);

/// Rotor-disk downwash on a body (DownwashSpec): the panels [offset, offset + count) whose
/// centroid lies in the cylinder of radius R about the shaft, on the -axis side of the hub, get
/// v_down added to their onset flow. It is stored in the kinematic velocity (W -> W - v_down, the
/// surface moving through a local stream of U + v_down at the ambient pressure), so the source
/// strengths take sigma -= n . v_down like the onset flow (eq. 12), the surface velocity includes
/// v_down and Bernoulli's total head is that of the local stream (docs/case-format.md,
/// "downwash"). Nothing happens when dw is disabled.
void add_rotor_downwash(const DownwashSpec& dw, const FrameState& fs, const Eigen::Vector3d& freestream,
                        const kernels::PanelSet& panels, int offset, int count, Eigen::MatrixX3d& kinematic,
                        Eigen::VectorXd& sigma);

}  // namespace upanel::solver
