// The body system's threaded matrix-vector product (solver/system_operator.hpp).
#include "solver/system_operator.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <cstdio>
#include <unsupported/Eigen/IterativeSolvers>

namespace upanel {
namespace {

TEST(SystemOperator, ProductEqualsTheUnsplitOneBitForBitOnAnyThreadCount) {
  // Rows are independent and each row block runs Eigen's own kernel over all columns in order,
  // so splitting the rows must not change a single bit (the loads of every run depend on it).
  for (const int n : {1, 255, 256, 257, 1000, 2938}) {
    const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n);
    const Eigen::VectorXd x = Eigen::VectorXd::Random(n);
    const Eigen::VectorXd serial = a * x;
    for (const int threads : {1, 2, 3}) {
      const int saved = omp_get_max_threads();
      omp_set_num_threads(threads);
      Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
      solver::parallel_gemv(a, x, 1.0, y);
      const solver::SystemOperator op(a);
      const Eigen::VectorXd z = op * x;
      omp_set_num_threads(saved);
      EXPECT_EQ((y - serial).cwiseAbs().maxCoeff(), 0.0) << "n " << n << ", " << threads << " threads";
      EXPECT_EQ((z - serial).cwiseAbs().maxCoeff(), 0.0) << "n " << n << ", " << threads << " threads (operator)";
    }
  }
}

TEST(SystemOperator, GmresOnTheOperatorSolvesTheSystem) {
  // A diagonally dominant system, as the panel method's: GMRES through the operator reaches the
  // LU solution to its tolerance.
  const int n = 600;
  Eigen::MatrixXd a = 0.01 * Eigen::MatrixXd::Random(n, n);
  a.diagonal().array() += 1.0;
  const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
  const Eigen::VectorXd exact = a.partialPivLu().solve(b);
  const solver::SystemOperator op(a);
  Eigen::GMRES<solver::SystemOperator, Eigen::IdentityPreconditioner> gmres;
  gmres.setTolerance(1e-12);
  gmres.compute(op);
  const Eigen::VectorXd x = gmres.solve(b);
  const double err = (x - exact).norm() / exact.norm();
  std::printf("GMRES on the operator: %ld iterations, relative error %.2e\n", static_cast<long>(gmres.iterations()),
              err);
  EXPECT_EQ(gmres.info(), Eigen::Success);
  EXPECT_LT(err, 1e-10);
}

}  // namespace
}  // namespace upanel
