// Unit tests of the treecode (solver/kernels/treecode.hpp) against direct summation (influence.hpp).
#include "solver/kernels/treecode.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "solver/kernels/influence.hpp"
#include "solver/kernels/panels.hpp"

namespace upanel {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Tolerances (each with its reason).

/// Relative error (to max |v| or max |phi| of the direct sum) of the treecode at
/// its default options.
constexpr double kTreecodeRelTol = 1e-4;
/// theta = 0 opens every cluster: only the summation order differs from the direct sum.
constexpr double kDirectRelTol = 1e-12;
/// Points on and near the sheet, whose nearby panels are always exact: they see only the far
/// clusters' truncation error, which is measured against the same budget.
constexpr double kNearRelTol = kTreecodeRelTol;

struct Errors {
  double max = 0.0;
  double rms = 0.0;
};

/// max and rms of |a_i - b_i| over rows, relative to max_i |b_i|.
Errors relative_errors(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::VectorXd diff = (a - b).rowwise().norm();
  const double scale = b.rowwise().norm().maxCoeff();
  Errors e;
  e.max = diff.maxCoeff() / scale;
  e.rms = std::sqrt(diff.squaredNorm() / static_cast<double>(diff.size())) / scale;
  return e;
}

/// A rolled-up wake-like sheet: a two-turn spiral cross-section (r = 0.05 + 0.5 s, s in [0, 1]
/// along the sheet) extruded over length 3 with a twist, nx × ns quads (normals along the sheet
/// normal), and a smooth strength like a tip vortex's circulation, varying downstream.
struct Sheet {
  kernels::PanelSet panels;
  Eigen::MatrixX3d nodes;
  Eigen::VectorXd mu;
};

Sheet spiral_sheet(int nx, int ns) {
  const double length = 3.0;
  const double turns = 4.0 * kPi;
  Eigen::MatrixX3d v((nx + 1) * (ns + 1), 3);
  for (int i = 0; i <= nx; ++i) {
    const double x = length * i / nx;
    for (int k = 0; k <= ns; ++k) {
      const double s = static_cast<double>(k) / ns;
      const double theta = turns * s + 0.3 * x;
      const double r = (0.05 + 0.5 * s) * (1.0 + 0.1 * x / length);
      v.row(i * (ns + 1) + k) << x, r * std::cos(theta), r * std::sin(theta);
    }
  }
  Eigen::MatrixX4i f(nx * ns, 4);
  Eigen::VectorXd mu(nx * ns);
  for (int i = 0; i < nx; ++i) {
    for (int k = 0; k < ns; ++k) {
      const int a = i * (ns + 1) + k;
      f.row(i * ns + k) << a, a + ns + 1, a + ns + 2, a + 1;
      const double x = length * (i + 0.5) / nx;
      const double s = (k + 0.5) / ns;
      mu(i * ns + k) = std::cos(0.5 * kPi * s) * (1.0 + 0.3 * std::sin(2.0 * kPi * x / length));
    }
  }
  return {kernels::make_panel_set(v, f), v, mu};
}

/// Points on the sheet (its nodes, where rings meet), just off it (centroids + 0.2 h along the
/// normal, h ~ panel size) and a random cloud around it.
Eigen::MatrixX3d sheet_targets(const Sheet& sheet, int num_random, unsigned seed) {
  const kernels::PanelSet& p = sheet.panels;
  const Eigen::Index nn = sheet.nodes.rows();
  Eigen::MatrixX3d pts(nn + p.size() + num_random, 3);
  pts.topRows(nn) = sheet.nodes;
  for (int j = 0; j < p.size(); ++j) pts.row(nn + j) = p.centroid.row(j) + 0.2 * p.radius(j) * p.normal.row(j);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::uniform_real_distribution<double> ux(-0.5, 3.5);
  for (int r = 0; r < num_random; ++r) pts.row(nn + p.size() + r) << ux(rng), u(rng), u(rng);
  return pts;
}

/// Random cloud of small randomly oriented quads (and triangles) in the unit cube.
kernels::PanelSet random_panels(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixX3d v(4 * n, 3);
  Eigen::MatrixX4i f(n, 4);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    Eigen::Vector3d a(g(rng), g(rng), g(rng));
    a.normalize();
    Eigen::Vector3d b = a.unitOrthogonal();
    const double h = 0.01 + 0.03 * u(rng);
    v.row(4 * j) = c - h * a - h * b;
    v.row(4 * j + 1) = c + h * a - 0.7 * h * b;
    v.row(4 * j + 2) = c + 1.2 * h * a + h * b;
    v.row(4 * j + 3) = c - h * a + 0.8 * h * b;
    f.row(j) << 4 * j, 4 * j + 1, 4 * j + 2, (j % 5 == 0 ? -1 : 4 * j + 3);
  }
  return kernels::make_panel_set(v, f);
}

/// 3000 random panels (random_panels(3000, panel_seed)) with random doublet and source strengths
/// in [-1, 1] and 3000 target points in [-0.2, 1.2]^3 (drawn from value_seed).
struct Cloud {
  kernels::PanelSet panels;
  Eigen::VectorXd mu;
  Eigen::VectorXd sigma;
  Eigen::MatrixX3d points;
};

Cloud random_cloud(unsigned panel_seed, unsigned value_seed) {
  Cloud c{random_panels(3000, panel_seed), {}, {}, Eigen::MatrixX3d(3000, 3)};
  std::mt19937 rng(value_seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> up(-0.2, 1.2);
  c.mu.resize(c.panels.size());
  c.sigma.resize(c.panels.size());
  for (int j = 0; j < c.panels.size(); ++j) {
    c.mu(j) = u(rng);
    c.sigma(j) = u(rng);
  }
  for (int i = 0; i < 3000; ++i) c.points.row(i) << up(rng), up(rng), up(rng);
  return c;
}

Eigen::VectorXd direct_potential(const kernels::PanelSet& panels, const Eigen::VectorXd& mu,
                                 const Eigen::VectorXd& sigma, const Eigen::MatrixX3d& points,
                                 const kernels::KernelOptions& kernel) {
  Eigen::MatrixXd C;
  Eigen::MatrixXd B;
  kernels::potential_influence(panels, points, false, kernel, C, sigma.size() != 0 ? &B : nullptr);
  Eigen::VectorXd phi = C * mu;
  if (sigma.size() != 0) phi += B * sigma;
  return phi;
}

void print(const char* what, const Errors& e) { std::printf("  %-58s max %.2e  rms %.2e\n", what, e.max, e.rms); }

TEST(Treecode, SpiralSheetVelocityAndPotentialAtDefaults) {
  const Sheet sheet = spiral_sheet(50, 60);
  const Eigen::MatrixX3d pts = sheet_targets(sheet, 1000, 7);
  const kernels::KernelOptions kernel;
  const kernels::TreecodeOptions options;
  const Eigen::MatrixX3d direct = kernels::induced_velocity(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, kernel);
  const Eigen::MatrixX3d tree = kernels::treecode_velocity(sheet.panels, sheet.mu, pts, kernel, options);
  const Errors ev = relative_errors(tree, direct);
  std::printf("spiral sheet, %d panels, %d points, theta %.2f, order %d:\n", sheet.panels.size(),
              static_cast<int>(pts.rows()), options.theta, options.order);
  print("velocity", ev);
  EXPECT_LT(ev.max, kTreecodeRelTol) << "expected < " << kTreecodeRelTol;
  EXPECT_LT(ev.rms, kTreecodeRelTol);

  // On the sheet (nodes) and just off it, relative to the same scale.
  const Eigen::Index on = sheet.nodes.rows() + sheet.panels.size();
  const double scale = direct.rowwise().norm().maxCoeff();
  const double near_err = (tree.topRows(on) - direct.topRows(on)).rowwise().norm().maxCoeff() / scale;
  std::printf("  %-58s max %.2e\n", "velocity at nodes and 0.2 h off the sheet", near_err);
  EXPECT_LT(near_err, kNearRelTol);

  const Eigen::VectorXd phi_direct = direct_potential(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, kernel);
  const Eigen::VectorXd phi_tree = kernels::treecode_potential(sheet.panels, sheet.mu, pts, kernel, options);
  const Errors ep = relative_errors(phi_tree, phi_direct);
  print("potential", ep);
  EXPECT_LT(ep.max, kTreecodeRelTol);
  EXPECT_LT(ep.rms, kTreecodeRelTol);

  // Collocation-like points exactly on the panels (centroids): in-plane values from the exact near field.
  const Eigen::VectorXd phi_c_direct =
      direct_potential(sheet.panels, sheet.mu, Eigen::VectorXd(), sheet.panels.centroid, kernel);
  const Eigen::VectorXd phi_c_tree =
      kernels::treecode_potential(sheet.panels, sheet.mu, sheet.panels.centroid, kernel, options);
  const Errors ec = relative_errors(phi_c_tree, phi_c_direct);
  print("potential at the panel centroids (on the sheet)", ec);
  EXPECT_LT(ec.max, kTreecodeRelTol);
}

TEST(Treecode, VortexCoreAndCutoffAreRespected) {
  const Sheet sheet = spiral_sheet(50, 60);
  const Eigen::MatrixX3d pts = sheet_targets(sheet, 500, 11);
  // The core about half a panel (a severe case), the cut-off the paper's kind at a tenth of it.
  // Exact rings on both sides: the direct method's point-doublet switch has errors of its own.
  kernels::KernelOptions cored;
  cored.core_radius = 0.03;
  cored.far_field_ratio = std::numeric_limits<double>::infinity();
  kernels::KernelOptions cut;
  cut.cutoff = 0.003;
  cut.far_field_ratio = std::numeric_limits<double>::infinity();
  const kernels::TreecodeOptions options;
  std::printf("spiral sheet, core_radius 0.03 or cutoff 0.003:\n");
  for (const kernels::KernelOptions& kernel : {cored, cut}) {
    const Eigen::MatrixX3d direct = kernels::induced_velocity(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, kernel);
    const Eigen::MatrixX3d tree = kernels::treecode_velocity(sheet.panels, sheet.mu, pts, kernel, options);
    const Errors e = relative_errors(tree, direct);
    print(kernel.core_radius > 0.0 ? "velocity, core" : "velocity, cut-off", e);
    EXPECT_LT(e.max, kTreecodeRelTol);
    // The kernel changes the answer by much more than the tolerance, so the test can see it.
    const Eigen::MatrixX3d plain =
        kernels::induced_velocity(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, kernels::KernelOptions{});
    const Errors effect = relative_errors(plain, direct);
    print("(effect of the kernel itself)", effect);
    EXPECT_GT(effect.max, 10.0 * kTreecodeRelTol);
  }
}

TEST(Treecode, RegularisedFarFieldMatchesDirectWithLargeCores) {
  // Cores from a tenth of a panel radius to four (the rotor case's is 0.2 blade chords): the far
  // field is expanded in the regularised kernel, so no cluster is kept back near the core and
  // the error stays the truncation error. Reference: exact rings everywhere (far_field_ratio =
  // inf, for both), so the direct method's own point-doublet switch, reported beside, does not
  // enter the comparison. A larger core lowers the peak velocity the errors are relative to
  // (17.1 -> 1.06 from core 0.005 to 0.2 here) while the absolute error falls less: at four
  // panel radii theta 0.3 keeps the budget.
  const Sheet sheet = spiral_sheet(50, 60);
  const Eigen::MatrixX3d pts = sheet_targets(sheet, 1000, 13);
  std::printf("spiral sheet %d panels (mean radius %.3f), %d points, cored:\n", sheet.panels.size(),
              sheet.panels.radius.mean(), static_cast<int>(pts.rows()));
  for (const auto& [core, theta] : {std::pair{0.005, 0.35}, std::pair{0.05, 0.35}, std::pair{0.2, 0.3}}) {
    kernels::KernelOptions exact;
    exact.core_radius = core;
    exact.far_field_ratio = std::numeric_limits<double>::infinity();
    kernels::KernelOptions switched = exact;
    switched.far_field_ratio = kernels::KernelOptions{}.far_field_ratio;
    kernels::TreecodeOptions options;
    options.theta = theta;
    const Eigen::MatrixX3d direct = kernels::induced_velocity(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, exact);
    const Eigen::MatrixX3d tree = kernels::treecode_velocity(sheet.panels, sheet.mu, pts, exact, options);
    char what[96];
    std::snprintf(what, sizeof what, "core %.3f, theta %.2f: treecode vs direct", core, theta);
    const Errors e = relative_errors(tree, direct);
    print(what, e);
    std::snprintf(what, sizeof what, "core %.3f: direct's point-doublet switch (ratio 20) vs exact", core);
    print(what,
          relative_errors(kernels::induced_velocity(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, switched), direct));
    EXPECT_LT(e.max, kTreecodeRelTol) << "core " << core;
    EXPECT_LT(e.rms, kTreecodeRelTol) << "core " << core;
  }
}

TEST(Treecode, RegularisedDoubletsWithSingularSources) {
  // Body panels on wake points: cored doublets and sources, which have no core.
  const Cloud cloud = random_cloud(17, 19);
  const kernels::PanelSet& panels = cloud.panels;
  const Eigen::VectorXd& mu = cloud.mu;
  const Eigen::VectorXd& sigma = cloud.sigma;
  const Eigen::MatrixX3d& pts = cloud.points;
  kernels::KernelOptions kernel;
  kernel.core_radius = 0.05;
  kernel.far_field_ratio = std::numeric_limits<double>::infinity();
  const Errors e = relative_errors(kernels::treecode_velocity(panels, mu, sigma, pts, kernel, {}),
                                   kernels::induced_velocity(panels, mu, sigma, pts, kernel));
  std::printf("random cloud, %d panels, core 0.05:\n", panels.size());
  print("velocity, cored doublets + sources", e);
  EXPECT_LT(e.max, kTreecodeRelTol);
  EXPECT_LT(e.rms, kTreecodeRelTol);
}

TEST(Treecode, ErrorDecreasesWithThetaAndOrder) {
  const Sheet sheet = spiral_sheet(40, 50);
  const Eigen::MatrixX3d pts = sheet_targets(sheet, 500, 3);
  const kernels::KernelOptions kernel;
  const Eigen::MatrixX3d direct = kernels::induced_velocity(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, kernel);
  std::printf("theta sequence (order %d), velocity, spiral sheet of %d panels:\n", kernels::TreecodeOptions{}.order,
              sheet.panels.size());
  std::vector<double> errs;
  for (const double theta : {0.9, 0.7, 0.5, 0.35, 0.25}) {
    kernels::TreecodeOptions o;
    o.theta = theta;
    const Errors e = relative_errors(kernels::treecode_velocity(sheet.panels, sheet.mu, pts, kernel, o), direct);
    std::printf("  theta %.2f: max %.2e  rms %.2e\n", theta, e.max, e.rms);
    errs.push_back(e.max);
  }
  for (std::size_t i = 1; i < errs.size(); ++i) EXPECT_LT(errs[i], errs[i - 1]) << "theta step " << i;
  std::printf("order sequence (theta 0.5):\n");
  std::vector<double> oerrs;
  for (int order = 1; order <= 6; ++order) {
    kernels::TreecodeOptions o;
    o.theta = 0.5;
    o.order = order;
    const Errors e = relative_errors(kernels::treecode_velocity(sheet.panels, sheet.mu, pts, kernel, o), direct);
    const Errors ep = relative_errors(kernels::treecode_potential(sheet.panels, sheet.mu, pts, kernel, o),
                                      direct_potential(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, kernel));
    std::printf("  order %d: velocity max %.2e rms %.2e | potential max %.2e rms %.2e\n", order, e.max, e.rms, ep.max,
                ep.rms);
    oerrs.push_back(e.max);
  }
  for (std::size_t i = 1; i < oerrs.size(); ++i) EXPECT_LT(oerrs[i], oerrs[i - 1]) << "order " << i + 1;
}

TEST(Treecode, RandomCloudWithSources) {
  const Cloud cloud = random_cloud(5, 9);
  const kernels::PanelSet& panels = cloud.panels;
  const Eigen::VectorXd& mu = cloud.mu;
  const Eigen::VectorXd& sigma = cloud.sigma;
  const Eigen::MatrixX3d& pts = cloud.points;
  const kernels::KernelOptions kernel;
  const kernels::TreecodeOptions options;
  std::printf("random cloud, %d panels, %d points:\n", panels.size(), static_cast<int>(pts.rows()));
  const Errors ev = relative_errors(kernels::treecode_velocity(panels, mu, pts, kernel, options),
                                    kernels::induced_velocity(panels, mu, Eigen::VectorXd(), pts, kernel));
  print("velocity, doublets", ev);
  EXPECT_LT(ev.max, kTreecodeRelTol);
  const Errors evs = relative_errors(kernels::treecode_velocity(panels, mu, sigma, pts, kernel, options),
                                     kernels::induced_velocity(panels, mu, sigma, pts, kernel));
  print("velocity, doublets + sources", evs);
  EXPECT_LT(evs.max, kTreecodeRelTol);
  const Errors ep = relative_errors(kernels::treecode_potential(panels, mu, sigma, pts, kernel, options),
                                    direct_potential(panels, mu, sigma, pts, kernel));
  print("potential, doublets + sources", ep);
  EXPECT_LT(ep.max, kTreecodeRelTol);
}

TEST(Treecode, ThetaZeroIsDirectSummation) {
  const Sheet sheet = spiral_sheet(20, 30);
  const Eigen::MatrixX3d pts = sheet_targets(sheet, 200, 1);
  const kernels::KernelOptions kernel;
  kernels::TreecodeOptions o;
  o.theta = 0.0;
  const Errors ev = relative_errors(kernels::treecode_velocity(sheet.panels, sheet.mu, pts, kernel, o),
                                    kernels::induced_velocity(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, kernel));
  const Errors ep = relative_errors(kernels::treecode_potential(sheet.panels, sheet.mu, pts, kernel, o),
                                    direct_potential(sheet.panels, sheet.mu, Eigen::VectorXd(), pts, kernel));
  print("theta = 0 vs direct: velocity", ev);
  print("theta = 0 vs direct: potential", ep);
  EXPECT_LT(ev.max, kDirectRelTol);
  EXPECT_LT(ep.max, kDirectRelTol);
}

TEST(Treecode, ResultDoesNotDependOnThreadCount) {
  const Sheet sheet = spiral_sheet(30, 40);
  const Eigen::MatrixX3d pts = sheet_targets(sheet, 300, 2);
  const kernels::KernelOptions kernel;
  const kernels::TreecodeOptions options;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Eigen::MatrixX3d v1 = kernels::treecode_velocity(sheet.panels, sheet.mu, pts, kernel, options);
  const Eigen::VectorXd p1 = kernels::treecode_potential(sheet.panels, sheet.mu, pts, kernel, options);
  omp_set_num_threads(3);
  const Eigen::MatrixX3d v3 = kernels::treecode_velocity(sheet.panels, sheet.mu, pts, kernel, options);
  const Eigen::VectorXd p3 = kernels::treecode_potential(sheet.panels, sheet.mu, pts, kernel, options);
  omp_set_num_threads(saved);
  EXPECT_EQ((v1 - v3).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((p1 - p3).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Treecode, RejectsBadInput) {
  const Sheet sheet = spiral_sheet(4, 4);
  const kernels::KernelOptions kernel;
  kernels::TreecodeOptions o;
  o.theta = 1.0;
  EXPECT_THROW((void)kernels::treecode_velocity(sheet.panels, sheet.mu, sheet.nodes, kernel, o), std::invalid_argument);
  o = kernels::TreecodeOptions{};
  o.order = 9;
  EXPECT_THROW((void)kernels::treecode_potential(sheet.panels, sheet.mu, sheet.nodes, kernel, o),
               std::invalid_argument);
  o = kernels::TreecodeOptions{};
  const Eigen::VectorXd short_mu = sheet.mu.head(3);
  EXPECT_THROW((void)kernels::treecode_velocity(sheet.panels, short_mu, sheet.nodes, kernel, o), std::invalid_argument);
  // Empty inputs give empty / zero results.
  EXPECT_EQ(kernels::treecode_velocity(sheet.panels, sheet.mu, Eigen::MatrixX3d(0, 3), kernel, o).rows(), 0);
}

}  // namespace
}  // namespace upanel
