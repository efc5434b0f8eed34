// The body system: influence of the bodies on themselves, the Kutta-folded newest wake rows,
// its factorisation, and the solve for the doublet strengths (paper eq. 13).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "solver/body_set.hpp"
#include "solver/kernels/influence.hpp"
#include "solver/simulation_input.hpp"
#include "solver/snapshot/snapshot.hpp"
#include "solver/wake.hpp"

namespace upanel::solver {

/// GMRES stops at this relative (preconditioned) residual: far below the discretisation error
/// and below the true-residual check kMaxRelativeResidual, so results match the dense LU.
inline constexpr double kGmresTolerance = 1e-12;
/// More iterations than this and the body blocks are refactorised from the current matrix.
inline constexpr int kGmresRefreshIterations = 30;
/// A dense LU solve leaves a relative residual of ~1e-15 on a well-posed system; above this
/// the system is (nearly) singular, e.g. overlapping or inside-out panels, and the run stops.
inline constexpr double kMaxRelativeResidual = 1e-8;

/// How one solve went.
struct LinearSolveSummary {
  double residual = 0.0;      ///< |A mu - rhs| / |rhs|
  bool iterative = false;     ///< GMRES on the body blocks (else the dense LU of this matrix)
  int iterations = 0;         ///< GMRES iterations over its attempts (0 for the dense LU)
  int max_iterations = 0;     ///< most GMRES iterations in one attempt
  bool refactorised = false;  ///< the body blocks were refactorised because GMRES slowed down
};

/// The system A mu = rhs of the body doublet strengths and what it reuses between steps: the
/// body-on-body influence C, B while the bodies move rigidly together, the LU of A while A
/// stays the same, the LU of each body's block as the GMRES preconditioner otherwise
/// (SolverOptions::Linear).
class BodySystem {
 public:
  /// How B (the right-hand side is -B sigma) is held.
  enum class Sources {
    Matrix,      ///< B itself
    RigidBasis,  ///< B Phi on each body's rigid source basis; every sigma must be its rigid motion's
                 ///< normal velocity plus a constant transpiration (else B is made again)
    Streamed,    ///< B sigma only, formed with A for the sigma update() sees (bodies moving relative
                 ///< to each other: A and B are new every step, B would be used once)
  };
  BodySystem(const SolverOptions& options, const kernels::KernelOptions& body_kernel,
             const kernels::KernelOptions& wake_kernel, Sources sources = Sources::Matrix)
      : options_(options), body_kernel_(body_kernel), wake_kernel_(wake_kernel), sources_(sources) {}

  /// Makes A current for the bodies' placement and the newest fold_rows wake rows, which the
  /// Kutta condition folds into the trailing-edge columns; assembles and factorises only what
  /// changed. `step` is the time step of this placement (recorded for steps()). Adds the times
  /// to phase_seconds ("assembly", "factorisation").
  void update(const BodySet& bodies, const WakeSet& wakes, int fold_rows, int step,
              std::map<std::string, double>& phase_seconds);

  /// The bodies placed at a step and the wake rows that step folded into A (as update got them).
  struct Placement {
    BodySet bodies;
    WakeSet wakes;
    int fold_rows = 1;
  };
  /// The steps whose placements what this system holds was built at, for a snapshot.
  [[nodiscard]] snapshot::BodySystemSteps steps() const;
  /// Rebuilds what steps() described (a resumed run), from `placement_at(step)` for each step
  /// it names: what A and the preconditioner reuse is then what the interrupted run held, so
  /// the next solve repeats it exactly. Does nothing when `steps` is not recorded.
  void restore(const snapshot::BodySystemSteps& steps, const std::function<Placement(int)>& placement_at);
  /// B sigma (#N) for the current placement and bodies.sigma: the right-hand side is its
  /// negative. RigidBasis: (B Phi) q, q the sigma's coordinates in the basis Phi; a sigma outside
  /// that basis (a caller's promise broken) makes B again from the placement. Streamed: what
  /// update() formed, or formed again (without keeping C) when sigma has changed since.
  [[nodiscard]] Eigen::VectorXd source_term(const BodySet& bodies);
  /// Whether B itself is held.
  [[nodiscard]] bool holds_source_matrix() const { return b_body_.size() > 0; }
  /// Solves A mu = rhs: the dense LU when it is current for A, else GMRES on the body blocks
  /// from `guess` (the last step's strengths, when of the right size). Refactorisation time is
  /// added to phase_seconds["factorisation"].
  LinearSolveSummary solve(const BodySet& bodies, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess,
                           Eigen::VectorXd& mu, std::map<std::string, double>& phase_seconds);
  /// Factorises the preconditioner (the body blocks) again from the current matrix, as a slow
  /// GMRES solve would.
  void refactorise_preconditioner(const BodySet& bodies) {
    factorise_blocks(bodies);
    ++factorisations_;
  }
  /// Dense LU factorisations so far (the full matrix and, when refactorised, the body blocks).
  [[nodiscard]] int factorisations() const { return factorisations_; }

 private:
  void factorise_blocks(const BodySet& bodies);
  /// C of the bodies as placed into a_ (its storage reused when it has the size already), and B
  /// as sources_ holds it.
  void body_influence(const BodySet& bodies);
  /// Adds the influence of the newest fold_rows wake rows to the trailing-edge columns of `a`,
  /// which hold C there: `a` becomes the system matrix A.
  void fold_wake(const BodySet& bodies, const WakeSet& wakes, int fold_rows, Eigen::MatrixXd& a) const;
  /// a_ as C with the fold of `wakes`: C's trailing-edge columns are put back from c_folded_,
  /// then folded again.
  void refold(const BodySet& bodies, const WakeSet& wakes, int fold_rows);
  /// After a_ has been assembled as C: keeps C's trailing-edge columns (those the fold changes).
  void keep_folded_columns(const WakeSet& wakes);
  /// Sources::RigidBasis, after b_body_ has been assembled: B Phi and Phi's decomposition per
  /// body, then B is freed (before any LU is allocated, so A and B are the peak).
  void project_sources(const BodySet& bodies);
  Eigen::VectorXd iterative_solve(const BodySet& bodies, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess,
                                  LinearSolveSummary& summary, std::map<std::string, double>& phase_seconds);

  SolverOptions options_;
  kernels::KernelOptions body_kernel_, wake_kernel_;
  std::vector<double> body_key_, fold_key_;
  Eigen::MatrixXd b_body_;  ///< B (Sources::Matrix)
  Sources sources_ = Sources::Matrix;
  /// Sources::Streamed: B sigma and the sigma it was formed for.
  Eigen::VectorXd b_sigma_, b_sigma_for_;
  /// Per body: the basis Phi_b (#n_b×7) of its rigid sources in body 0's frame (n, x × n, 1),
  /// its least-squares decomposition; and B Phi (#N×7 per body).
  std::vector<Eigen::MatrixXd> basis_;
  std::vector<Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>> basis_solver_;
  Eigen::MatrixXd b_basis_;
  /// The system matrix: C, with the newest wake rows folded into its trailing-edge columns. C
  /// itself is not kept: the fold changes only those columns, so they are kept aside
  /// (c_folded_, the columns folded_columns_ of C) and A is refolded in place.
  Eigen::MatrixXd a_;
  std::vector<int> folded_columns_;
  Eigen::MatrixXd c_folded_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
  bool have_body_ = false, have_lu_ = false;
  bool lu_current_ = false;  ///< lu_ factorises a_ itself (else only the body blocks are current)
  /// LU factors of each body's own block of a_ (its panels, its Kutta-folded rows) at the last
  /// factorisation: the GMRES preconditioner while the bodies move relative to each other.
  /// Empty for a single body, whose one block is the whole matrix: lu_ is its factors then,
  /// so the N x N factors are held once.
  std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>> block_lu_;
  /// Several bodies' blocks of the dense LU's matrix, not factorised yet (factorise_blocks
  /// runs when GMRES first needs them, after the full LU is freed).
  bool blocks_pending_ = false;
  int factorisations_ = 0;
  /// Steps of the placements of C, of a_ and of the matrix block_lu_ factorises.
  int body_step_ = -1, system_step_ = -1, block_body_step_ = -1, block_system_step_ = -1;
};

}  // namespace upanel::solver
