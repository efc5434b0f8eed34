// The body system's matrix as an operator for Eigen's iterative solvers: y = A x with the rows
// shared between the threads. Eigen threads matrix-matrix products only, and GMRES spends its
// time in matrix-vector products, which are bound by memory bandwidth: one N x N pass per
// product, so two cores read the matrix nearly twice as fast as one.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace upanel::solver {

/// Fixed row blocks of SystemOperator's product (the last one takes the remainder): each block's
/// rows are summed by Eigen's own column-major kernel over all columns in order, so the result
/// is the same for any number of threads and bit for bit the unsplit product's (tested).
inline constexpr Eigen::Index kOperatorRowBlock = 256;

/// y += alpha A x, rows in blocks of kOperatorRowBlock across the OpenMP threads.
void parallel_gemv(const Eigen::MatrixXd& a, const Eigen::Ref<const Eigen::VectorXd>& x, double alpha,
                   Eigen::Ref<Eigen::VectorXd> y);

class SystemOperator;

}  // namespace upanel::solver

namespace Eigen::internal {
// The operator looks like a sparse matrix to the solvers (Eigen's matrix-free example).
template <>
struct traits<upanel::solver::SystemOperator> : public traits<SparseMatrix<double>> {};
}  // namespace Eigen::internal

namespace upanel::solver {

/// A dense matrix (not owned) whose products with vectors run on all threads.
class SystemOperator : public Eigen::EigenBase<SystemOperator> {
 public:
  using Scalar = double;
  using RealScalar = double;
  using StorageIndex = int;
  enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic, IsRowMajor = false };

  explicit SystemOperator(const Eigen::MatrixXd& a) : a_(&a) {}
  [[nodiscard]] Eigen::Index rows() const { return a_->rows(); }
  [[nodiscard]] Eigen::Index cols() const { return a_->cols(); }
  [[nodiscard]] const Eigen::MatrixXd& matrix() const { return *a_; }

  /// A default (not alias-free) product, so that Eigen evaluates `b - A x` as the dense matrix's:
  /// b, then A x subtracted in place, which rounds as the dense solver did.
  template <typename Rhs>
  Eigen::Product<SystemOperator, Rhs> operator*(const Eigen::MatrixBase<Rhs>& x) const {
    return Eigen::Product<SystemOperator, Rhs>(*this, x.derived());
  }

 private:
  const Eigen::MatrixXd* a_;
};

}  // namespace upanel::solver

namespace Eigen::internal {
template <typename Rhs>
struct generic_product_impl<upanel::solver::SystemOperator, Rhs, SparseShape, DenseShape, GemvProduct>
    : generic_product_impl_base<upanel::solver::SystemOperator, Rhs,
                                generic_product_impl<upanel::solver::SystemOperator, Rhs>> {
  template <typename Dest>
  static void scaleAndAddTo(Dest& dst, const upanel::solver::SystemOperator& lhs, const Rhs& rhs, const double& alpha) {
    const Eigen::VectorXd x = rhs;  // the solvers pass vector expressions; one contiguous copy
    Eigen::VectorXd y = dst;
    upanel::solver::parallel_gemv(lhs.matrix(), x, alpha, y);
    dst = y;
  }
};
}  // namespace Eigen::internal
