// Benchmarks of influence-matrix assembly, induced velocity and the dense Dirichlet solve.
// Figures and the machine they came from: bench/RESULTS.md.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <utility>

#include "solver/kernels/influence.hpp"
#include "solver/kernels/panels.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

/// Latitude-longitude unit sphere with exactly nlat * nlon panels: nlon triangles at each pole,
/// quads elsewhere, outward normals (the mesh a body-of-revolution generator produces).
upanel::kernels::PanelSet latlong_sphere(int nlat, int nlon) {
  const int nv = 2 + (nlat - 1) * nlon;
  Eigen::MatrixX3d v(nv, 3);
  v.row(0) << 0, 0, 1;
  for (int k = 1; k < nlat; ++k) {
    const double theta = kPi * k / nlat;
    for (int j = 0; j < nlon; ++j) {
      const double phi = 2 * kPi * j / nlon;
      v.row(1 + (k - 1) * nlon + j) << std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
          std::cos(theta);
    }
  }
  v.row(nv - 1) << 0, 0, -1;
  Eigen::MatrixX4i f(nlat * nlon, 4);
  int row = 0;
  const auto ring = [nlon](int k, int j) { return 1 + (k - 1) * nlon + (j % nlon); };
  for (int j = 0; j < nlon; ++j) f.row(row++) << 0, ring(1, j), ring(1, j + 1), -1;
  for (int k = 1; k < nlat - 1; ++k) {
    for (int j = 0; j < nlon; ++j) f.row(row++) << ring(k, j), ring(k + 1, j), ring(k + 1, j + 1), ring(k, j + 1);
  }
  for (int j = 0; j < nlon; ++j) f.row(row++) << ring(nlat - 1, j), nv - 1, ring(nlat - 1, j + 1), -1;
  return upanel::kernels::make_panel_set(v, f);
}

/// (nlat, nlon) with nlat * nlon == n and nlon / nlat close to 2 (square panels at the equator).
std::pair<int, int> sphere_grid(int n) {
  int best_lat = 1;
  double best = 1e300;
  for (int nlat = 3; nlat * nlat <= n; ++nlat) {
    if (n % nlat != 0) continue;
    const double aspect = static_cast<double>(n / nlat) / nlat;
    if (std::abs(std::log(aspect / 2.0)) < best) {
      best = std::abs(std::log(aspect / 2.0));
      best_lat = nlat;
    }
  }
  return {best_lat, n / best_lat};
}

upanel::kernels::PanelSet sphere_with(int n) {
  const std::pair<int, int> g = sphere_grid(n);
  return latlong_sphere(g.first, g.second);
}

/// Rectangular wing of aspect ratio 6, NACA 0012 section, cosine chordwise spacing: nc panels
/// around the section (upper + lower), ns spanwise, closed at the tips by flat triangle fans.
/// Thin bodies have many near pairs across the thickness, the hard case for the near field.
upanel::kernels::PanelSet naca_wing(int nc, int ns) {
  const double span = 6.0;
  const int half = nc / 2;
  std::vector<Eigen::Vector2d> section;  // from the trailing edge over the upper side and back
  for (int i = 0; i <= half; ++i) {
    const double x = 0.5 * (1 + std::cos(kPi * i / half));
    const double t =
        0.6 * (0.2969 * std::sqrt(x) - 0.126 * x - 0.3516 * x * x + 0.2843 * x * x * x - 0.1036 * x * x * x * x);
    section.emplace_back(x, t);
  }
  for (int i = half - 1; i >= 1; --i)
    section.emplace_back(section[static_cast<std::size_t>(i)].x(), -section[static_cast<std::size_t>(i)].y());
  const int np = static_cast<int>(section.size());  // closed loop (trailing edge shared)
  Eigen::MatrixX3d v((ns + 1) * np + 2, 3);
  for (int s = 0; s <= ns; ++s) {
    const double y = span * (static_cast<double>(s) / ns - 0.5);
    for (int i = 0; i < np; ++i)
      v.row(s * np + i) << section[static_cast<std::size_t>(i)].x(), y, section[static_cast<std::size_t>(i)].y();
  }
  const int tip0 = (ns + 1) * np;
  v.row(tip0) << 0.4, -0.5 * span, 0.0;
  v.row(tip0 + 1) << 0.4, 0.5 * span, 0.0;
  Eigen::MatrixX4i f(ns * np + 2 * np, 4);
  int row = 0;
  for (int s = 0; s < ns; ++s) {
    for (int i = 0; i < np; ++i) {
      const int a = s * np + i;
      const int b = s * np + (i + 1) % np;
      f.row(row++) << a, b, b + np, a + np;
    }
  }
  for (int i = 0; i < np; ++i) {
    f.row(row++) << tip0, (i + 1) % np, i, -1;
    f.row(row++) << tip0 + 1, ns * np + i, ns * np + (i + 1) % np, -1;
  }
  return upanel::kernels::make_panel_set(v, f);
}

/// Fraction of (point, panel) pairs evaluated with the exact formulas.
double near_fraction(const upanel::kernels::PanelSet& ps, double ratio) {
  long long near = 0;
  for (int i = 0; i < ps.size(); ++i) {
    for (int j = 0; j < ps.size(); ++j) {
      const double r = (ps.centroid.row(i) - ps.centroid.row(j)).norm();
      near += r <= ratio * ps.radius(j) ? 1 : 0;
    }
  }
  return static_cast<double>(near) / (static_cast<double>(ps.size()) * ps.size());
}

void set_counters(benchmark::State& state, const upanel::kernels::PanelSet& ps, double ratio) {
  const double pairs = static_cast<double>(ps.size()) * ps.size();
  state.counters["panels"] = ps.size();
  state.counters["threads"] = omp_get_max_threads();
  state.counters["pairs/s"] = benchmark::Counter(pairs, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["near_frac"] = near_fraction(ps, ratio);
}

/// C and B of a closed body at its collocation points (the steady Dirichlet system).
void BM_assemble_sphere(benchmark::State& state) {
  const upanel::kernels::PanelSet ps = sphere_with(static_cast<int>(state.range(0)));
  upanel::kernels::KernelOptions options;
  Eigen::MatrixXd C;
  Eigen::MatrixXd B;
  for (auto _ : state) {
    upanel::kernels::potential_influence(ps, ps.centroid, true, options, C, &B);
    benchmark::DoNotOptimize(C.data());
    benchmark::DoNotOptimize(B.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, ps, options.far_field_ratio);
}
BENCHMARK(BM_assemble_sphere)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(3000)
    ->Arg(4000)
    ->Arg(8000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The 3000-panel sphere at other far-field ratios (cost of accuracy; docs/theory.md).
void BM_assemble_sphere_ratio(benchmark::State& state) {
  const upanel::kernels::PanelSet ps = sphere_with(3000);
  upanel::kernels::KernelOptions options;
  options.far_field_ratio = static_cast<double>(state.range(0));
  Eigen::MatrixXd C;
  Eigen::MatrixXd B;
  for (auto _ : state) {
    upanel::kernels::potential_influence(ps, ps.centroid, true, options, C, &B);
    benchmark::DoNotOptimize(C.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, ps, options.far_field_ratio);
  state.counters["ratio"] = options.far_field_ratio;
}
BENCHMARK(BM_assemble_sphere_ratio)
    ->Arg(5)
    ->Arg(10)
    ->Arg(20)
    ->Arg(40)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// A thin closed wing, 3000 panels (60 around x 48 spanwise + 120 tip triangles).
void BM_assemble_wing(benchmark::State& state) {
  const upanel::kernels::PanelSet ps = naca_wing(60, 48);
  upanel::kernels::KernelOptions options;
  Eigen::MatrixXd C;
  Eigen::MatrixXd B;
  for (auto _ : state) {
    upanel::kernels::potential_influence(ps, ps.centroid, true, options, C, &B);
    benchmark::DoNotOptimize(C.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, ps, options.far_field_ratio);
}
BENCHMARK(BM_assemble_wing)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Velocity at every collocation point from all panels (wake roll-up / surface-velocity cost).
void BM_induced_velocity(benchmark::State& state) {
  const upanel::kernels::PanelSet ps = sphere_with(static_cast<int>(state.range(0)));
  upanel::kernels::KernelOptions options;
  const Eigen::VectorXd mu = Eigen::VectorXd::LinSpaced(ps.size(), -1.0, 1.0);
  const Eigen::VectorXd sigma = Eigen::VectorXd::LinSpaced(ps.size(), 0.5, -0.5);
  // Points slightly off the surface, as wake corners are.
  const Eigen::MatrixX3d points = 1.02 * ps.centroid;
  for (auto _ : state) {
    Eigen::MatrixX3d v = upanel::kernels::induced_velocity(ps, mu, sigma, points, options);
    benchmark::DoNotOptimize(v.data());
  }
  set_counters(state, ps, options.far_field_ratio);
}
BENCHMARK(BM_induced_velocity)->Arg(3000)->Unit(benchmark::kMillisecond)->UseRealTime();

/// Dense solve of the Dirichlet system C mu = -B sigma (Eigen PartialPivLU, factor + solve).
void BM_dense_solve(benchmark::State& state) {
  const upanel::kernels::PanelSet ps = sphere_with(static_cast<int>(state.range(0)));
  Eigen::MatrixXd C;
  Eigen::MatrixXd B;
  upanel::kernels::potential_influence(ps, ps.centroid, true, upanel::kernels::KernelOptions{}, C, &B);
  // Sphere in a unit stream along x: sigma = -n . U (K&P §12.3 Dirichlet formulation).
  const Eigen::VectorXd sigma = -ps.normal.col(0);
  const Eigen::VectorXd rhs = -B * sigma;
  for (auto _ : state) {
    Eigen::PartialPivLU<Eigen::MatrixXd> lu(C);
    Eigen::VectorXd mu = lu.solve(rhs);
    benchmark::DoNotOptimize(mu.data());
  }
  state.counters["panels"] = ps.size();
  state.counters["threads"] = Eigen::nbThreads();
}
BENCHMARK(BM_dense_solve)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(3000)
    ->Arg(4000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_dense_solve)->Arg(8000)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
