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
  template <typename Rhs>
  [[nodiscard]] Eigen::VectorXd solve(const Eigen::MatrixBase<Rhs>& b) const {
    Eigen::VectorXd x(b.size());
    for (std::size_t k = 0; k < blocks_->size(); ++k) {
      const Eigen::Index o = (*offsets_)[k];
      const Eigen::Index n = (*offsets_)[k + 1] - o;
      x.segment(o, n) = (*blocks_)[k]->solve(b.segment(o, n));
    }
    return x;
  }
  [[nodiscard]] Eigen::ComputationInfo info() const { return Eigen::Success; }

 private:
  const std::vector<int>* offsets_ = nullptr;
  const std::vector<const Eigen::PartialPivLU<Eigen::MatrixXd>*>* blocks_ = nullptr;
};
}  // namespace upanel::solver
