// Threaded matrix-vector product of the body system (system_operator.hpp).
#include "solver/system_operator.hpp"

#include <algorithm>

namespace upanel::solver {

void parallel_gemv(const Eigen::MatrixXd& a, const Eigen::Ref<const Eigen::VectorXd>& x, double alpha,
                   Eigen::Ref<Eigen::VectorXd> y) {
  const Eigen::Index n = a.rows();
  const Eigen::Index block = kOperatorRowBlock;
  // The remainder joins the last block: a block of one row would be a dot product, which Eigen
  // sums in another order than its matrix-vector kernel.
  const Eigen::Index blocks = std::max<Eigen::Index>(1, n / block);
#pragma omp parallel for schedule(static) default(none) shared(a, x, alpha, y, n, block, blocks)
  for (Eigen::Index b = 0; b < blocks; ++b) {
    const Eigen::Index r0 = b * block;
    const Eigen::Index rows = b + 1 == blocks ? n - r0 : block;
    y.segment(r0, rows).noalias() += alpha * (a.middleRows(r0, rows) * x);
  }
}

}  // namespace upanel::solver
