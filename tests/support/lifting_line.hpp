// Prandtl's lifting line for an untwisted rectangular wing (Glauert series, collocation on the
// half span): the reference of the wing validation tests.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

namespace upanel::testing {

/// Which half of the Glauert series: a symmetric loading (incidence, n = 1, 3, 5, ...) or an
/// antisymmetric one (roll, n = 2, 4, 6, ...).
enum class Loading { Symmetric, Antisymmetric };

/// The series term n of coefficient j.
[[nodiscard]] inline int glauert_n(Loading loading, int j) {
  return loading == Loading::Symmetric ? 2 * j + 1 : 2 * (j + 1);
}

/// Coefficients A_n (n = glauert_n(loading, j), j < terms) of Gamma = 2 b V sum A_n sin(n theta)
/// for aspect ratio `ar`, section lift slope `a0` and the geometric incidence alpha(theta) [rad],
/// 2y/b = -cos(theta): the monoplane equation sum A_n sin(n theta) (mu n + sin theta) =
/// mu alpha sin theta, mu = a0 / (4 AR), at `terms` points 0 < theta < pi/2.
[[nodiscard]] inline std::vector<double> glauert_coefficients(double ar, double a0, Loading loading, int terms,
                                                              const std::function<double(double)>& alpha) {
  const double mu = a0 / (4.0 * ar);
  Eigen::MatrixXd m(terms, terms);
  Eigen::VectorXd rhs(terms);
  for (int i = 0; i < terms; ++i) {
    const double th = (i + 0.5) * 0.5 * std::numbers::pi / terms;
    for (int j = 0; j < terms; ++j) {
      const double n = glauert_n(loading, j);
      m(i, j) = std::sin(n * th) * (mu * n + std::sin(th));
    }
    rhs(i) = mu * alpha(th) * std::sin(th);
  }
  const Eigen::VectorXd x = m.partialPivLu().solve(rhs);
  return {x.data(), x.data() + x.size()};
}

}  // namespace upanel::testing
