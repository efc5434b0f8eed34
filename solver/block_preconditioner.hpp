// The preconditioner of the body system's GMRES: each body's own block, factorised.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace upanel::solver {

/// Block-Jacobi preconditioner for Eigen's GMRES: the LU factors of each body's own block of
/// the system matrix (bodies far apart couple weakly, so GMRES converges in a few iterations).
class BodyBlockPreconditioner {
 public:
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };
  void set(const std::vector<int>* offsets, const std::vector<const Eigen::PartialPivLU<Eigen::MatrixXd>*>* blocks) {
    offsets_ = offsets;
    blocks_ = blocks;
  }
  template <typename M>
  BodyBlockPreconditioner& analyzePattern(const M&) {
    return *this;
  }
  template <typename M>
  BodyBlockPreconditioner& factorize(const M&) {
    return *this;
  }
  template <typename M>
  BodyBlockPreconditioner& compute(const M&) {
    return *this;
  }
  /// The blocks are independent: one thread each (same result for any thread count).
  template <typename Rhs>
  [[nodiscard]] Eigen::VectorXd solve(const Eigen::MatrixBase<Rhs>& b) const {
    const Eigen::VectorXd rhs = b;
    Eigen::VectorXd x(rhs.size());
    const int num_blocks = static_cast<int>(blocks_->size());
#pragma omp parallel for schedule(dynamic, 1) if (num_blocks > 1) default(none) shared(rhs, x, num_blocks)
    for (int k = 0; k < num_blocks; ++k) {
      const auto u = static_cast<std::size_t>(k);
      const Eigen::Index o = (*offsets_)[u];
      const Eigen::Index n = (*offsets_)[u + 1] - o;
      x.segment(o, n) = (*blocks_)[u]->solve(rhs.segment(o, n));
    }
    return x;
  }
  [[nodiscard]] Eigen::ComputationInfo info() const { return Eigen::Success; }

 private:
  const std::vector<int>* offsets_ = nullptr;
  const std::vector<const Eigen::PartialPivLU<Eigen::MatrixXd>*>* blocks_ = nullptr;
};
}  // namespace upanel::solver
