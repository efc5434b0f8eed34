// Treecode vs direct summation for wake doublet panels: velocity at the wake nodes (rollup) and
// potential at body points (wake-on-body right-hand side). Figures: bench/RESULTS.md; the
// scaling plot: bench/scaling.py.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

#include "solver/kernels/influence.hpp"
#include "solver/kernels/panels.hpp"
#include "solver/kernels/treecode.hpp"

namespace {

constexpr double kPi = std::numbers::pi;
/// Spanwise panels of the wake (the Wagner case has 100): N wake panels = kSpan * rows.
constexpr int kSpan = 100;

struct Wake {
  upanel::kernels::PanelSet panels;
  Eigen::MatrixX3d nodes;
  Eigen::VectorXd mu;
};

/// A rolled-up wake of n ~ N panels: kSpan panels across a two-turn spiral cross-section
/// (r = 0.05 ... 0.55, the tip vortex of a wing of span ~1), rows of 0.04 downstream with a twist,
/// smooth strength; panel size ~0.04 everywhere, so a longer wake = a later time step.
Wake rolled_up_wake(int n) {
  const int rows = std::max(1, n / kSpan);
  const double dx = 0.04;
  const double turns = 4.0 * kPi;
  Eigen::MatrixX3d v((rows + 1) * (kSpan + 1), 3);
  for (int i = 0; i <= rows; ++i) {
    const double x = dx * i;
    for (int k = 0; k <= kSpan; ++k) {
      const double s = static_cast<double>(k) / kSpan;
      const double theta = turns * s + 0.3 * x;
      const double r = 0.05 + 0.5 * s;
      v.row(i * (kSpan + 1) + k) << x, r * std::cos(theta), r * std::sin(theta);
    }
  }
  Eigen::MatrixX4i f(rows * kSpan, 4);
  Eigen::VectorXd mu(rows * kSpan);
  for (int i = 0; i < rows; ++i) {
    for (int k = 0; k < kSpan; ++k) {
      const int a = i * (kSpan + 1) + k;
      f.row(i * kSpan + k) << a, a + kSpan + 1, a + kSpan + 2, a + 1;
      mu(i * kSpan + k) = std::cos(0.5 * kPi * (k + 0.5) / kSpan) * (1.0 + 0.3 * std::sin(0.5 * dx * i));
    }
  }
  return {upanel::kernels::make_panel_set(v, f), v, mu};
}

/// 3000 body points on an ellipsoid just ahead of the wake (semi-axes 1, 0.6, 0.6 about x = -1.05).
Eigen::MatrixX3d body_points() {
  const int nlat = 40;
  const int nlon = 75;
  Eigen::MatrixX3d p(nlat * nlon, 3);
  for (int a = 0; a < nlat; ++a) {
    const double th = kPi * (a + 0.5) / nlat;
    for (int b = 0; b < nlon; ++b) {
      const double ph = 2.0 * kPi * b / nlon;
      p.row(a * nlon + b) << -1.05 + std::cos(th), 0.6 * std::sin(th) * std::cos(ph), 0.6 * std::sin(th) * std::sin(ph);
    }
  }
  return p;
}

const Wake& wake(int n) {
  static std::map<int, Wake> cache;
  auto it = cache.find(n);
  if (it == cache.end()) it = cache.emplace(n, rolled_up_wake(n)).first;
  return it->second;
}

/// Direct results are cached: the treecode benchmarks report their error against them.
const Eigen::MatrixX3d& direct_velocity(int n) {
  static std::map<int, Eigen::MatrixX3d> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    const Wake& w = wake(n);
    it = cache.emplace(n, upanel::kernels::induced_velocity(w.panels, w.mu, Eigen::VectorXd(), w.nodes, {})).first;
  }
  return it->second;
}

/// exact = far_field_ratio infinite: the exact panel integrals for every pair, the reference
/// that the direct method's own point-doublet far field (ratio 20) also approximates.
const Eigen::VectorXd& direct_potential(int n, bool exact) {
  static std::map<std::pair<int, bool>, Eigen::VectorXd> cache;
  auto it = cache.find({n, exact});
  if (it == cache.end()) {
    const Wake& w = wake(n);
    upanel::kernels::KernelOptions k;
    if (exact) k.far_field_ratio = std::numeric_limits<double>::infinity();
    Eigen::MatrixXd C;
    upanel::kernels::potential_influence(w.panels, body_points(), false, k, C, nullptr);
    it = cache.emplace(std::make_pair(n, exact), Eigen::VectorXd(C * w.mu)).first;
  }
  return it->second;
}

/// Largest N for which the treecode benchmarks compute the direct answer for their error.
constexpr int kMaxDirect = 30000;
/// Largest N for which the velocity error is also measured against the exact integrals.
constexpr int kMaxExactVelocity = 10000;

upanel::kernels::TreecodeOptions options_from(const benchmark::State& state) {
  upanel::kernels::TreecodeOptions o;
  if (state.range(1) > 0) o.theta = static_cast<double>(state.range(1)) / 100.0;
  if (state.range(2) > 0) o.order = static_cast<int>(state.range(2));
  return o;
}

void BM_DirectVelocity(benchmark::State& state) {
  const Wake& w = wake(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const Eigen::MatrixX3d v = upanel::kernels::induced_velocity(w.panels, w.mu, Eigen::VectorXd(), w.nodes, {});
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["panels"] = w.panels.size();
  state.counters["points"] = static_cast<double>(w.nodes.rows());
}

void BM_TreecodeVelocity(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Wake& w = wake(n);
  const upanel::kernels::TreecodeOptions o = options_from(state);
  Eigen::MatrixX3d v;
  for (auto _ : state) {
    v = upanel::kernels::treecode_velocity(w.panels, w.mu, w.nodes, {}, o);
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["panels"] = w.panels.size();
  state.counters["points"] = static_cast<double>(w.nodes.rows());
  state.counters["theta"] = o.theta;
  state.counters["order"] = o.order;
  if (n <= kMaxDirect) {
    const Eigen::MatrixX3d& d = direct_velocity(n);
    const double scale = d.rowwise().norm().maxCoeff();
    const Eigen::VectorXd diff = (v - d).rowwise().norm();
    state.counters["err_max"] = diff.maxCoeff() / scale;
    state.counters["err_rms"] = std::sqrt(diff.squaredNorm() / static_cast<double>(diff.size())) / scale;
  }
  if (n <= kMaxExactVelocity) {
    upanel::kernels::KernelOptions k;
    k.far_field_ratio = std::numeric_limits<double>::infinity();
    const Eigen::MatrixX3d e = upanel::kernels::induced_velocity(w.panels, w.mu, Eigen::VectorXd(), w.nodes, k);
    const double scale = e.rowwise().norm().maxCoeff();
    state.counters["err_exact_max"] = (v - e).rowwise().norm().maxCoeff() / scale;
    state.counters["direct_vs_exact"] = (direct_velocity(n) - e).rowwise().norm().maxCoeff() / scale;
  }
}

void BM_DirectPotential(benchmark::State& state) {
  const Wake& w = wake(static_cast<int>(state.range(0)));
  const Eigen::MatrixX3d body = body_points();
  Eigen::MatrixXd C;
  for (auto _ : state) {
    upanel::kernels::potential_influence(w.panels, body, false, {}, C, nullptr);
    const Eigen::VectorXd phi = C * w.mu;
    benchmark::DoNotOptimize(phi.data());
  }
  state.counters["panels"] = w.panels.size();
  state.counters["points"] = static_cast<double>(body.rows());
}

void BM_TreecodePotential(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Wake& w = wake(n);
  const Eigen::MatrixX3d body = body_points();
  const upanel::kernels::TreecodeOptions o = options_from(state);
  Eigen::VectorXd phi;
  for (auto _ : state) {
    phi = upanel::kernels::treecode_potential(w.panels, w.mu, body, {}, o);
    benchmark::DoNotOptimize(phi.data());
  }
  state.counters["panels"] = w.panels.size();
  state.counters["points"] = static_cast<double>(body.rows());
  if (n <= kMaxDirect) {
    const Eigen::VectorXd& d = direct_potential(n, false);
    const Eigen::VectorXd diff = (phi - d).cwiseAbs();
    state.counters["err_max"] = diff.maxCoeff() / d.cwiseAbs().maxCoeff();
    state.counters["err_rms"] =
        std::sqrt(diff.squaredNorm() / static_cast<double>(diff.size())) / d.cwiseAbs().maxCoeff();
    const Eigen::VectorXd& e = direct_potential(n, true);
    state.counters["err_exact_max"] = (phi - e).cwiseAbs().maxCoeff() / e.cwiseAbs().maxCoeff();
    state.counters["direct_vs_exact"] = (d - e).cwiseAbs().maxCoeff() / e.cwiseAbs().maxCoeff();
  }
}

// Args: N wake panels, theta * 100 (0 = default), order (0 = default).
BENCHMARK(BM_DirectVelocity)
    ->Args({1000, 0, 0})
    ->Args({3000, 0, 0})
    ->Args({10000, 0, 0})
    ->Args({30000, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TreecodeVelocity)
    ->Args({1000, 0, 0})
    ->Args({3000, 0, 0})
    ->Args({10000, 0, 0})
    ->Args({30000, 0, 0})
    ->Args({100000, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// Accuracy against cost at N = 10^4.
BENCHMARK(BM_TreecodeVelocity)
    ->ArgsProduct({{10000}, {25, 35, 45}, {3, 4, 5, 6}})
    ->Name("BM_TreecodeVelocityOptions")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_DirectPotential)
    ->Args({1000, 0, 0})
    ->Args({3000, 0, 0})
    ->Args({10000, 0, 0})
    ->Args({30000, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_TreecodePotential)
    ->Args({1000, 0, 0})
    ->Args({3000, 0, 0})
    ->Args({10000, 0, 0})
    ->Args({30000, 0, 0})
    ->Args({100000, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
