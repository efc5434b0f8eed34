// Constant-strength source and doublet panel kernels (exact flat-panel integrals, far-field
// point singularities, vortex rings) and the dense OpenMP loops built on them.
#include "solver/kernels/influence.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace upanel::kernels {
namespace {

constexpr double kInv4Pi = 0.25 * std::numbers::inv_pi;
constexpr double kInv2Pi = 0.5 * std::numbers::inv_pi;

/// |z| below this fraction of the panel radius counts as "in the panel plane": the doublet
/// potential is then exactly 0 outside and the interior limit -1/2 inside. 1e-12 is far below
/// any geometric scale but above the round-off of z for coplanar neighbours (~1e-16 * distance),
/// so collocation points of a flat sheet see exact zeros instead of +-1e-17 noise.
constexpr double kPlaneSnap = 1e-12;

// ---------------------------------------------------------------------------------------------
// Branch-free log1p and atan2 so that the near-field loops vectorise (glibc's scalar calls were
// ~80% of the exact-kernel time). Both use truncated Taylor series with exact coefficients after
// range reduction. Against glibc 2.36 std::log1p / std::atan2 over 2e7 random arguments spanning
// 30 decades the largest differences were 2.2 ulp and 1.3 ulp.

constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 split (fdlibm): k * kLn2Hi is exact
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kSqrt2 = std::numbers::sqrt2;
constexpr double kPiOver2 = 0.5 * std::numbers::pi;
constexpr double kPiOver4 = 0.25 * std::numbers::pi;
constexpr double kTanPiOver8 = 0.41421356237309504880;  // sqrt(2) - 1

/// log(1 + t) for t >= 0 (other inputs give unspecified finite or non-finite values; callers
/// mask them). 1 + t = 2^k m with m in [1/sqrt2, sqrt2); log m = 2 atanh(s), s = f / (2 + f),
/// f = m - 1 (or f = t itself when k = 0, which keeps full accuracy for small t); |s| <= 0.1716,
/// so 11 series terms reach 1e-17 relative.
[[gnu::always_inline]] inline double log1p_nonnegative(double t) {
  const double u = 1.0 + t;
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(u);
  // Biased exponent as a double without an int64 -> double conversion (not in SSE2/AVX2).
  const double biased = std::bit_cast<double>((bits >> 52) | 0x4330000000000000ULL) - 4503599627370496.0;
  const double mantissa = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL);
  const bool high = mantissa > kSqrt2;
  const double m = high ? 0.5 * mantissa : mantissa;
  const double k = (high ? biased + 1.0 : biased) - 1023.0;
  const double f = k == 0.0 ? t : m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  double p = 1.0 / 21.0;
  p = p * z + 1.0 / 19.0;
  p = p * z + 1.0 / 17.0;
  p = p * z + 1.0 / 15.0;
  p = p * z + 1.0 / 13.0;
  p = p * z + 1.0 / 11.0;
  p = p * z + 1.0 / 9.0;
  p = p * z + 1.0 / 7.0;
  p = p * z + 1.0 / 5.0;
  p = p * z + 1.0 / 3.0;
  const double log_m = 2.0 * s + 2.0 * s * (z * p);
  return k * kLn2Hi + (log_m + k * kLn2Lo);
}

/// atan2(y, x) for finite arguments (atan2(0, 0) = 0). Octant reduction to t in [0, 1], then
/// t > tan(pi/8) -> (t - 1) / (t + 1) + pi/4, so |t| <= 0.4142 and 20 Taylor terms reach 1e-17.
[[gnu::always_inline]] inline double atan2_finite(double y, double x) {
  const double ax = std::abs(x);
  const double ay = std::abs(y);
  const bool swap = ay > ax;
  const double hi = swap ? ay : ax;
  const double lo = swap ? ax : ay;
  // t = lo / hi; for t > tan(pi/8) use (t - 1) / (t + 1) = (lo - hi) / (lo + hi): one division.
  const bool reduce = lo > kTanPiOver8 * hi;
  const double num = reduce ? lo - hi : lo;
  const double den = reduce ? lo + hi : hi;
  const double r = num / (den > 0.0 ? den : 1.0);
  const double z = r * r;
  double p = -1.0 / 39.0;
  p = p * z + 1.0 / 37.0;
  p = p * z - 1.0 / 35.0;
  p = p * z + 1.0 / 33.0;
  p = p * z - 1.0 / 31.0;
  p = p * z + 1.0 / 29.0;
  p = p * z - 1.0 / 27.0;
  p = p * z + 1.0 / 25.0;
  p = p * z - 1.0 / 23.0;
  p = p * z + 1.0 / 21.0;
  p = p * z - 1.0 / 19.0;
  p = p * z + 1.0 / 17.0;
  p = p * z - 1.0 / 15.0;
  p = p * z + 1.0 / 13.0;
  p = p * z - 1.0 / 11.0;
  p = p * z + 1.0 / 9.0;
  p = p * z - 1.0 / 7.0;
  p = p * z + 1.0 / 5.0;
  p = p * z - 1.0 / 3.0;
  double a = r + r * (z * p);
  a = reduce ? kPiOver4 + a : a;
  a = swap ? kPiOver2 - a : a;
  a = x < 0.0 ? std::numbers::pi - a : a;
  return std::copysign(a, y);
}

/// Everything the kernels need about one panel, precomputed once per call (AoS: the dense
/// loops keep one panel in registers while sweeping over the points).
struct PanelKernel {
  double c[3];  // centroid, world frame
  double l[3];  // in-plane axis
  double m[3];  // in-plane axis, n x l
  double n[3];  // unit normal
  double x[4];  // projected corners, local (l, m) coordinates about the centroid
  double y[4];
  double tx[4];  // unit tangent of edge e (corner e -> corner e+1), local; 0 for a zero-length edge
  double ty[4];
  double d[4];           // edge length
  double gap_min[4];     // an edge's log term is dropped when r_a + r_b - d <= gap_min (see make_kernel)
  double two_area1;      // twice the signed area of triangle (0 1 2), local
  double two_area2;      // twice the signed area of triangle (0 2 3), local
  double area_4pi;       // area / (4 pi)
  double far2;           // squared far-field switch distance
  double plane_tol;      // |z| <= plane_tol is in the panel plane
  double w[4][3];        // world corners (vortex ring)
  double r0[4][3];       // world edge vectors w[e+1] - w[e]
  double cut2_r0sq[4];   // cutoff^2 |r0|^2: segment dropped when |r1 x r2|^2 <= this
  double core2_r0sq[4];  // core_radius^2 |r0|^2: added to |r1 x r2|^2
  double core2;          // core_radius^2: added to |r1|^2, |r2|^2 and R^2 of the point doublet
};

void check_options(const KernelOptions& options) {
  if (!(options.far_field_ratio > 0.0)) {
    throw std::invalid_argument("KernelOptions.far_field_ratio: got " + std::to_string(options.far_field_ratio) +
                                ", expected > 0 (may be +infinity)");
  }
  if (!(options.core_radius >= 0.0) || !std::isfinite(options.core_radius)) {
    throw std::invalid_argument("KernelOptions.core_radius: got " + std::to_string(options.core_radius) +
                                ", expected finite >= 0");
  }
  if (!(options.cutoff >= 0.0) || !std::isfinite(options.cutoff)) {
    throw std::invalid_argument("KernelOptions.cutoff: got " + std::to_string(options.cutoff) +
                                ", expected finite >= 0");
  }
}

void check_index(const PanelSet& panels, int j) {
  if (j < 0 || j >= panels.size()) {
    throw std::out_of_range("panel index " + std::to_string(j) + " outside [0, " + std::to_string(panels.size()) + ")");
  }
}

PanelKernel make_kernel(const PanelSet& panels, int j, const KernelOptions& options) {
  PanelKernel k{};
  for (int a = 0; a < 3; ++a) {
    k.c[a] = panels.centroid(j, a);
    k.l[a] = panels.l(j, a);
    k.m[a] = panels.m(j, a);
    k.n[a] = panels.normal(j, a);
  }
  for (int c = 0; c < 4; ++c) {
    k.x[c] = panels.local(j, 2 * c);
    k.y[c] = panels.local(j, 2 * c + 1);
    for (int a = 0; a < 3; ++a) k.w[c][a] = panels.corners(j, 3 * c + a);
  }
  const double cutoff2 = options.cutoff * options.cutoff;
  for (int e = 0; e < 4; ++e) {
    const int b = (e + 1) & 3;
    const double ex = k.x[b] - k.x[e];
    const double ey = k.y[b] - k.y[e];
    const double len = std::hypot(ex, ey);
    k.d[e] = len;
    k.tx[e] = len > 0.0 ? ex / len : 0.0;
    k.ty[e] = len > 0.0 ? ey / len : 0.0;
    // r_a + r_b - d <= 2 cutoff^2 / d is the prolate spheroid with foci at the edge ends and
    // semi-minor axis ~cutoff: there the log term (~ log(1/distance)) is singular and, for the
    // potential, multiplied by a vanishing distance. A zero-length edge is always dropped.
    k.gap_min[e] = len > 0.0 ? 2.0 * cutoff2 / len : std::numeric_limits<double>::infinity();
  }
  const double core2 = options.core_radius * options.core_radius;
  for (int e = 0; e < 4; ++e) {
    const int b = (e + 1) & 3;
    double r0sq = 0.0;
    for (int a = 0; a < 3; ++a) {
      k.r0[e][a] = k.w[b][a] - k.w[e][a];
      r0sq += k.r0[e][a] * k.r0[e][a];
    }
    k.cut2_r0sq[e] = cutoff2 * r0sq;
    k.core2_r0sq[e] = core2 * r0sq;
  }
  k.core2 = core2;
  k.two_area1 = (k.x[1] - k.x[0]) * (k.y[2] - k.y[0]) - (k.y[1] - k.y[0]) * (k.x[2] - k.x[0]);
  k.two_area2 = (k.x[2] - k.x[0]) * (k.y[3] - k.y[0]) - (k.y[2] - k.y[0]) * (k.x[3] - k.x[0]);
  k.area_4pi = panels.area(j) * kInv4Pi;
  const double radius = panels.radius(j);
  const double switch_distance = options.far_field_ratio * radius;
  k.far2 = radius > 0.0 ? switch_distance * switch_distance : 0.0;
  k.plane_tol = kPlaneSnap * radius;
  return k;
}

/// Point p in the panel's local frame (l, m, n) about its centroid.
struct Local {
  double x;
  double y;
  double z;
};

[[gnu::always_inline]] inline Local to_local(const PanelKernel& k, double dx, double dy, double dz) {
  return {dx * k.l[0] + dy * k.l[1] + dz * k.l[2], dx * k.m[0] + dy * k.m[1] + dz * k.m[2],
          dx * k.n[0] + dy * k.n[1] + dz * k.n[2]};
}

/// Crossing-number test of the in-plane point (x, y) against the projected polygon (half-open
/// rule, so a ray through a corner counts once). Written with double flags and selects rather
/// than bool logic, which GCC does not vectorise; x < x_crossing is tested as the sign of a cross
/// product, so there is no division.
[[gnu::always_inline]] inline bool inside_polygon(const PanelKernel& k, double x, double y) {
  double crossings = 0.0;
  for (int e = 0; e < 4; ++e) {
    const int b = (e + 1) & 3;
    const double ya = k.y[e];
    const double yb = k.y[b];
    const double straddles = (ya > y ? 1.0 : 0.0) - (yb > y ? 1.0 : 0.0);  // +-1 or 0
    const double side = (x - k.x[e]) * (yb - ya) - (y - ya) * (k.x[b] - k.x[e]);
    crossings += side * (yb - ya) < 0.0 ? straddles * straddles : 0.0;
  }
  return crossings == 1.0 ? true : crossings == 3.0;
}

/// Result of exact_terms.
struct ExactTerms {
  double phi_d;  // unit doublet potential
  double z;      // local z after snapping to the plane
  double L[4];   // L[e] = integral along edge e of ds / r = ln((r_a + r_b + d) / (r_a + r_b - d))
  double u[4];   // signed in-plane distance from the point to edge line e (> 0 on the panel side)
};

/// Exact flat-panel integrals at local point (x, y, z). z is replaced by 0 when the point is in
/// the panel plane (kPlaneSnap). Branch-free, so it can run inside `omp simd` loops.
///
/// Doublet: phi_d = Omega / (4 pi), Omega the signed solid angle of the panel (positive on the
/// +n side; Katz & Plotkin §10.4.2, where it appears as the sum of Hess–Smith arctangents). It
/// is evaluated with the triangle formula of van Oosterom & Strackee (IEEE Trans. Biomed. Eng.
/// BME-30, 1983), tan(Omega_t / 2) = N / D with R_i = corner_i - p,
/// N = R1 . (R2 x R3), D = R1 R2 R3 + (R1.R2) R3 + (R1.R3) R2 + (R2.R3) R1, on the split
/// (0 1 2) + (0 2 3). The two half angles are added as the argument of (D1 + i N1)(D2 + i N2):
/// one atan2 per panel, and as |Omega| < 2 pi off the plane, Omega / 2 lies in (-pi, pi) so no
/// branch correction is needed. In local coordinates N_t = 2 A_t z (A_t the signed triangle
/// area, sign flipped so Omega > 0 above), exact even far away. A triangle's second half (0 2 2)
/// has N = 0, D >= 0 and adds nothing. In the plane, the crossing-number test decides between
/// the interior limit -1/2 and 0.
[[gnu::always_inline]] inline ExactTerms exact_terms(const PanelKernel& k, double x, double y, double z_in) {
  ExactTerms t;
  const double z = std::abs(z_in) <= k.plane_tol ? 0.0 : z_in;
  t.z = z;
  const double z2 = z * z;
  double dx[4];
  double dy[4];
  double r[4];
  for (int c = 0; c < 4; ++c) {
    dx[c] = k.x[c] - x;
    dy[c] = k.y[c] - y;
    r[c] = std::sqrt(dx[c] * dx[c] + dy[c] * dy[c] + z2);
  }
  for (int e = 0; e < 4; ++e) {
    const int b = (e + 1) & 3;
    const double gap = (r[e] + r[b]) - k.d[e];
    // Katz & Plotkin §10.4.1 (Hess–Smith edge term): the edge integral of 1/r, as log1p(2 d / gap) so it
    // keeps full relative accuracy far from the edge, where the log argument tends to 1.
    const double term = log1p_nonnegative(2.0 * k.d[e] / (gap > k.gap_min[e] ? gap : 1.0));
    t.L[e] = gap > k.gap_min[e] ? term : 0.0;
    t.u[e] = dx[e] * k.ty[e] - dy[e] * k.tx[e];
  }
  const double dot01 = dx[0] * dx[1] + dy[0] * dy[1] + z2;
  const double dot02 = dx[0] * dx[2] + dy[0] * dy[2] + z2;
  const double dot03 = dx[0] * dx[3] + dy[0] * dy[3] + z2;
  const double dot12 = dx[1] * dx[2] + dy[1] * dy[2] + z2;
  const double dot23 = dx[2] * dx[3] + dy[2] * dy[3] + z2;
  const double den1 = r[0] * r[1] * r[2] + dot01 * r[2] + dot02 * r[1] + dot12 * r[0];
  const double den2 = r[0] * r[2] * r[3] + dot02 * r[3] + dot03 * r[2] + dot23 * r[0];
  const double num1 = k.two_area1 * z;
  const double num2 = k.two_area2 * z;
  const double off_plane = atan2_finite(den1 * num2 + num1 * den2, den1 * den2 - num1 * num2) * kInv2Pi;
  const double in_plane = inside_polygon(k, x, y) ? -0.5 : 0.0;
  t.phi_d = z == 0.0 ? in_plane : off_plane;
  return t;
}

/// Source potential from the exact terms: phi_s = -1/(4 pi) [sum_e u_e L_e - z * 4 pi phi_d]
/// (Katz & Plotkin §10.4.1, quadrilateral source potential, with |z| * Omega = 4 pi z phi_d).
[[gnu::always_inline]] inline double source_potential(const ExactTerms& t) {
  return -kInv4Pi * (t.u[0] * t.L[0] + t.u[1] * t.L[1] + t.u[2] * t.L[2] + t.u[3] * t.L[3]) + t.z * t.phi_d;
}

struct Vec3 {
  double x;
  double y;
  double z;
};

/// Exact source velocity at offset (dx, dy, dz) from the centroid: local components
/// (1/4pi) sum_e nu_e L_e in the plane, nu_e = (ty, -tx) the outward edge normal (Katz & Plotkin
/// §10.4.1, the eq. 10.89/10.90 form), and phi_d along n (the normal derivative of the 1/r integral is the
/// solid-angle integral, so the normal velocity jumps by 1 across the sheet).
[[gnu::always_inline]] inline Vec3 source_velocity_exact(const PanelKernel& k, double dx, double dy, double dz) {
  const Local p = to_local(k, dx, dy, dz);
  const ExactTerms t = exact_terms(k, p.x, p.y, p.z);
  const double vn = t.phi_d;
  const double vl = kInv4Pi * (k.ty[0] * t.L[0] + k.ty[1] * t.L[1] + k.ty[2] * t.L[2] + k.ty[3] * t.L[3]);
  const double vm = -kInv4Pi * (k.tx[0] * t.L[0] + k.tx[1] * t.L[1] + k.tx[2] * t.L[2] + k.tx[3] * t.L[3]);
  return {vl * k.l[0] + vm * k.m[0] + vn * k.n[0], vl * k.l[1] + vm * k.m[1] + vn * k.n[1],
          vl * k.l[2] + vm * k.m[2] + vn * k.n[2]};
}

/// Biot–Savart terms of the four segments of ring k at point p: for segment e (corner e to
/// e + 1), q = r_e x r_(e+1) (r_c = p - corner c), |q|^2, and
/// proj = r0 . (r_e / |r_e|_d - r_(e+1) / |r_(e+1)|_d) with |r|_d = sqrt(|r|^2 + core2); the
/// segment's velocity is -1/(4 pi) proj q / (|q|^2 + core2 |r0|^2), dropped where
/// |q|^2 <= cutoff^2 |r0|^2. With core2 = delta^2 this is the Rosenhead–Moore kernel
/// (x - y) / (|x - y|^2 + delta^2)^(3/2) integrated exactly along the segment, so a ring's far
/// field is the regularised dipole of doublet_velocity_at and the treecode's expansion.
struct RingSegments {
  double qx[4];
  double qy[4];
  double qz[4];
  double cross2[4];
  double proj[4];
};

[[gnu::always_inline]] inline RingSegments ring_segments(const PanelKernel& k, double px, double py, double pz,
                                                         double core2) {
  double rx[4];
  double ry[4];
  double rz[4];
  double inv_rn[4];
  for (int c = 0; c < 4; ++c) {
    rx[c] = px - k.w[c][0];
    ry[c] = py - k.w[c][1];
    rz[c] = pz - k.w[c][2];
    const double rn2 = rx[c] * rx[c] + ry[c] * ry[c] + rz[c] * rz[c] + core2;
    inv_rn[c] = 1.0 / std::sqrt(rn2 > 0.0 ? rn2 : 1.0);  // rn2 = 0 only where the segment is dropped
  }
  RingSegments g;
  for (int e = 0; e < 4; ++e) {
    const int b = (e + 1) & 3;
    g.qx[e] = ry[e] * rz[b] - rz[e] * ry[b];
    g.qy[e] = rz[e] * rx[b] - rx[e] * rz[b];
    g.qz[e] = rx[e] * ry[b] - ry[e] * rx[b];
    g.cross2[e] = g.qx[e] * g.qx[e] + g.qy[e] * g.qy[e] + g.qz[e] * g.qz[e];
    g.proj[e] = (k.r0[e][0] * rx[e] + k.r0[e][1] * ry[e] + k.r0[e][2] * rz[e]) * inv_rn[e] -
                (k.r0[e][0] * rx[b] + k.r0[e][1] * ry[b] + k.r0[e][2] * rz[b]) * inv_rn[b];
  }
  return g;
}

/// Velocity of a unit doublet panel as the vortex ring of its world corners, circulation -1 in
/// corner order (clockwise seen from +n): with phi_d = +1/2 above and -1/2 below, the flow
/// crosses the panel along -n. Each segment is Biot–Savart (Katz & Plotkin §10.4.5, straight vortex
/// segment) with the cut-off (zero when |r1 x r2|^2 <= cutoff^2 |r0|^2, i.e. within `cutoff` of
/// the segment line; this also removes zero-length segments and points on a corner) and, for
/// core_radius = delta > 0, the Rosenhead–Moore kernel integrated along each segment (see
/// ring_segments: velocity ~ h / (h^2 + delta^2) at distance h from the segment). Branch-free.
[[gnu::always_inline]] inline Vec3 ring_velocity(const PanelKernel& k, double px, double py, double pz) {
  const RingSegments g = ring_segments(k, px, py, pz, k.core2);
  double sx = 0.0;
  double sy = 0.0;
  double sz = 0.0;
  for (int e = 0; e < 4; ++e) {
    // Loads outside the select: a conditional load "could trap" and blocks if-conversion.
    const double cut = k.cut2_r0sq[e];
    const double core = k.core2_r0sq[e];
    const bool keep = g.cross2[e] > cut;
    const double f = keep ? g.proj[e] / (g.cross2[e] + core) : 0.0;
    sx += f * g.qx[e];
    sy += f * g.qy[e];
    sz += f * g.qz[e];
  }
  return {-kInv4Pi * sx, -kInv4Pi * sy, -kInv4Pi * sz};
}

UnitPotential potential_at(const PanelKernel& k, double px, double py, double pz) {
  const double dx = px - k.c[0];
  const double dy = py - k.c[1];
  const double dz = pz - k.c[2];
  const double r2 = dx * dx + dy * dy + dz * dz;
  const Local p = to_local(k, dx, dy, dz);
  if (r2 > k.far2) {
    // Point doublet and point source of the panel's area at its centroid (far field).
    const double inv_r = 1.0 / std::sqrt(r2);
    return {k.area_4pi * p.z * inv_r * inv_r * inv_r, -k.area_4pi * inv_r};
  }
  const ExactTerms t = exact_terms(k, p.x, p.y, p.z);
  return {t.phi_d, source_potential(t)};
}

Vec3 source_velocity_at(const PanelKernel& k, double px, double py, double pz) {
  const double dx = px - k.c[0];
  const double dy = py - k.c[1];
  const double dz = pz - k.c[2];
  const double r2 = dx * dx + dy * dy + dz * dz;
  if (r2 > k.far2) {
    // Point source: A (p - c) / (4 pi R^3).
    const double s = k.area_4pi / (r2 * std::sqrt(r2));
    return {s * dx, s * dy, s * dz};
  }
  return source_velocity_exact(k, dx, dy, dz);
}

Vec3 doublet_velocity_at(const PanelKernel& k, double px, double py, double pz) {
  const double dx = px - k.c[0];
  const double dy = py - k.c[1];
  const double dz = pz - k.c[2];
  const double r2 = dx * dx + dy * dy + dz * dz;
  if (r2 > k.far2) {
    // Point doublet: grad(A z / (4 pi R^3)) = A / (4 pi) (n / R^3 - 3 z (p - c) / R^5), and with
    // a core the ring's regularised far field: R^2 = r^2 + delta^2 and n (1 - 3 delta^2 / R^2)
    // (docs/theory.md, "Vortex core").
    const double big_r2 = r2 + k.core2;
    const double inv_r2 = 1.0 / big_r2;
    const double s = k.area_4pi * inv_r2 / std::sqrt(big_r2);
    const double t = 3.0 * (dx * k.n[0] + dy * k.n[1] + dz * k.n[2]) * inv_r2;
    const double cn = 1.0 - 3.0 * k.core2 * inv_r2;
    return {s * (cn * k.n[0] - t * dx), s * (cn * k.n[1] - t * dy), s * (cn * k.n[2] - t * dz)};
  }
  return ring_velocity(k, px, py, pz);
}

std::vector<PanelKernel> make_kernels(const PanelSet& panels, const KernelOptions& options) {
  const int n = panels.size();
  std::vector<PanelKernel> kernels(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) kernels[static_cast<std::size_t>(j)] = make_kernel(panels, j, options);
  return kernels;
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
// The hot loops are compiled for AVX-512, AVX2 and baseline x86-64 and picked at load time
// (ifunc). -ffp-contract=off (CMakeLists.txt) keeps the clones' results bit-identical.
#define UPANEL_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define UPANEL_KERNEL_CLONES
#endif

/// Points per near-field block: the gathered coordinates and results stay in L1.
constexpr int kNearBlock = 64;

/// Column j of C (and B) for all points: a vectorised far-field sweep over every point, then
/// the exact formulas on the gathered near points in vectorised blocks. `dist2` and `near` are
/// scratch of num_points entries.
UPANEL_KERNEL_CLONES void fill_column(const PanelKernel& k, int j, const double* px, const double* py, const double* pz,
                                      int num_points, bool self_term, double* cj, double* bj, double* dist2,
                                      int* near) {
  const double cx = k.c[0];
  const double cy = k.c[1];
  const double cz = k.c[2];
  const double nx = k.n[0];
  const double ny = k.n[1];
  const double nz = k.n[2];
  const double a4 = k.area_4pi;
  // Far field (point doublet and point source) for every point; near entries are overwritten.
  if (bj != nullptr) {
#pragma omp simd
    for (int i = 0; i < num_points; ++i) {
      const double dx = px[i] - cx;
      const double dy = py[i] - cy;
      const double dz = pz[i] - cz;
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double inv_r = 1.0 / std::sqrt(r2);  // r2 = 0 only for near points, overwritten below
      const double zn = dx * nx + dy * ny + dz * nz;
      cj[i] = a4 * zn * inv_r * inv_r * inv_r;
      bj[i] = -a4 * inv_r;
      dist2[i] = r2;
    }
  } else {
#pragma omp simd
    for (int i = 0; i < num_points; ++i) {
      const double dx = px[i] - cx;
      const double dy = py[i] - cy;
      const double dz = pz[i] - cz;
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double inv_r = 1.0 / std::sqrt(r2);
      const double zn = dx * nx + dy * ny + dz * nz;
      cj[i] = a4 * zn * inv_r * inv_r * inv_r;
      dist2[i] = r2;
    }
  }
  int num_near = 0;
  const double far2 = k.far2;
  for (int i = 0; i < num_points; ++i) {
    near[num_near] = i;
    num_near += dist2[i] <= far2 ? 1 : 0;
  }
  alignas(64) double bx[kNearBlock];
  alignas(64) double by[kNearBlock];
  alignas(64) double bz[kNearBlock];
  alignas(64) double out_d[kNearBlock];
  alignas(64) double out_s[kNearBlock];
  for (int q0 = 0; q0 < num_near; q0 += kNearBlock) {
    const int nb = std::min(kNearBlock, num_near - q0);
    const int* idx = near + q0;
    for (int t = 0; t < nb; ++t) {
      const int i = idx[t];
      const Local p = to_local(k, px[i] - cx, py[i] - cy, pz[i] - cz);
      bx[t] = p.x;
      by[t] = p.y;
      bz[t] = p.z;
    }
#pragma omp simd
    for (int t = 0; t < nb; ++t) {
      const ExactTerms e = exact_terms(k, bx[t], by[t], bz[t]);
      out_d[t] = e.phi_d;
      out_s[t] = source_potential(e);
    }
    for (int t = 0; t < nb; ++t) cj[idx[t]] = out_d[t];
    if (bj != nullptr) {
      for (int t = 0; t < nb; ++t) bj[idx[t]] = out_s[t];
    }
  }
  if (self_term) {
    // Collocation point of panel j on itself, taken from the interior side (header contract);
    // the source term is the in-plane value at the centroid.
    cj[j] = -0.5;
    if (bj != nullptr) bj[j] = source_potential(exact_terms(k, 0.0, 0.0, 0.0));
  }
}

/// Exact near-field velocities of panel k at gathered world points, added with weights mu_j
/// (doublet) and sigma_j (source). kDoublet / kSource drop the unused half at compile time.
template <bool kDoublet, bool kSource>
[[gnu::always_inline]] inline void near_velocity_block(const PanelKernel& k, double mu_j, double sigma_j, int nb,
                                                       const double* bx, const double* by, const double* bz, double* ox,
                                                       double* oy, double* oz) {
#pragma omp simd
  for (int t = 0; t < nb; ++t) {
    double vx = 0.0;
    double vy = 0.0;
    double vz = 0.0;
    if constexpr (kDoublet) {
      const Vec3 v = ring_velocity(k, bx[t], by[t], bz[t]);
      vx += mu_j * v.x;
      vy += mu_j * v.y;
      vz += mu_j * v.z;
    }
    if constexpr (kSource) {
      const Vec3 v = source_velocity_exact(k, bx[t] - k.c[0], by[t] - k.c[1], bz[t] - k.c[2]);
      vx += sigma_j * v.x;
      vy += sigma_j * v.y;
      vz += sigma_j * v.z;
    }
    ox[t] = vx;
    oy[t] = vy;
    oz[t] = vz;
  }
}

/// The far-field sweep of accumulate_velocity: point doublet and point source of panel k at every
/// point, dist2 set for the near pass. With kCore the doublet is regularised as
/// doublet_velocity_at's (R^2 = r^2 + delta^2); the source has no core, and without kSource (a
/// wake ring, sigma = 0) its root and division are skipped. Without kCore the sweep skips the
/// core's extra division and root. Inlined into each clone of its caller.
template <bool kCore, bool kSource = true>
[[gnu::always_inline]] inline void far_velocity_sweep(const PanelKernel& k, double mu_a, double sigma_a,
                                                      const double* px, const double* py, const double* pz, int n,
                                                      double* vx, double* vy, double* vz, double* dist2) {
  const double cx = k.c[0];
  const double cy = k.c[1];
  const double cz = k.c[2];
  const double nx = k.n[0];
  const double ny = k.n[1];
  const double nz = k.n[2];
  const double far2 = k.far2;
  const double core2 = k.core2;
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const double dx = px[i] - cx;
    const double dy = py[i] - cy;
    const double dz = pz[i] - cz;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const bool far = r2 > far2;
    const double safe_r2 = far ? r2 : 1.0;
    const double inv_r2 = 1.0 / safe_r2;
    const double zn = dx * nx + dy * ny + dz * nz;
    double s_mu;
    double s_sigma;
    double t;
    double cn;
    if constexpr (kCore) {
      const double big_r2 = safe_r2 + core2;
      const double inv_big_r2 = 1.0 / big_r2;
      s_mu = far ? mu_a * inv_big_r2 / std::sqrt(big_r2) : 0.0;
      if constexpr (kSource) {
        s_sigma = far ? sigma_a * inv_r2 / std::sqrt(safe_r2) : 0.0;
      } else {
        s_sigma = 0.0;
      }
      t = 3.0 * zn * inv_big_r2 * s_mu;
      cn = (1.0 - 3.0 * core2 * inv_big_r2) * s_mu;
    } else {
      const double inv_r3 = inv_r2 / std::sqrt(safe_r2);
      s_mu = far ? mu_a * inv_r3 : 0.0;
      s_sigma = far ? sigma_a * inv_r3 : 0.0;
      t = 3.0 * zn * inv_r2 * s_mu;
      cn = s_mu;
    }
    // Point doublet grad(A z / 4 pi R^3) and point source A (p - c) / (4 pi R^3).
    vx[i] += cn * nx + (s_sigma - t) * dx;
    vy[i] += cn * ny + (s_sigma - t) * dy;
    vz[i] += cn * nz + (s_sigma - t) * dz;
    dist2[i] = r2;
  }
}

/// Adds the velocity of panel k (strengths mu_j, sigma_j) at n points to (vx, vy, vz): the
/// vectorised far-field sweep, then the exact kernels on the near points. `dist2` and `near`
/// are scratch of n entries.
UPANEL_KERNEL_CLONES void accumulate_velocity(const PanelKernel& k, double mu_j, double sigma_j, const double* px,
                                              const double* py, const double* pz, int n, double* vx, double* vy,
                                              double* vz, double* dist2, int* near) {
  const double mu_a = k.area_4pi * mu_j;
  const double sigma_a = k.area_4pi * sigma_j;
  const double far2 = k.far2;
  if (k.core2 == 0.0) {
    far_velocity_sweep<false>(k, mu_a, sigma_a, px, py, pz, n, vx, vy, vz, dist2);
  } else if (sigma_j == 0.0) {
    far_velocity_sweep<true, false>(k, mu_a, sigma_a, px, py, pz, n, vx, vy, vz, dist2);
  } else {
    far_velocity_sweep<true>(k, mu_a, sigma_a, px, py, pz, n, vx, vy, vz, dist2);
  }
  int num_near = 0;
  for (int i = 0; i < n; ++i) {
    near[num_near] = i;
    num_near += dist2[i] <= far2 ? 1 : 0;
  }
  alignas(64) double bx[kNearBlock];
  alignas(64) double by[kNearBlock];
  alignas(64) double bz[kNearBlock];
  alignas(64) double ox[kNearBlock];
  alignas(64) double oy[kNearBlock];
  alignas(64) double oz[kNearBlock];
  for (int q0 = 0; q0 < num_near; q0 += kNearBlock) {
    const int nb = std::min(kNearBlock, num_near - q0);
    const int* idx = near + q0;
    for (int t = 0; t < nb; ++t) {
      bx[t] = px[idx[t]];
      by[t] = py[idx[t]];
      bz[t] = pz[idx[t]];
    }
    if (mu_j != 0.0 && sigma_j != 0.0) {
      near_velocity_block<true, true>(k, mu_j, sigma_j, nb, bx, by, bz, ox, oy, oz);
    } else if (mu_j != 0.0) {
      near_velocity_block<true, false>(k, mu_j, sigma_j, nb, bx, by, bz, ox, oy, oz);
    } else {
      near_velocity_block<false, true>(k, mu_j, sigma_j, nb, bx, by, bz, ox, oy, oz);
    }
    for (int t = 0; t < nb; ++t) {
      vx[idx[t]] += ox[t];
      vy[idx[t]] += oy[t];
      vz[idx[t]] += oz[t];
    }
  }
}

/// Points of wake_on_points as struct-of-arrays: position, velocity, squared core, group.
struct WakePoints {
  const double* px;
  const double* py;
  const double* pz;
  const double* vpx;
  const double* vpy;
  const double* vpz;
  const double* core2;
  const int* group;
  [[nodiscard]] WakePoints offset(int i0) const {
    return {px + i0, py + i0, pz + i0, vpx + i0, vpy + i0, vpz + i0, core2 + i0, group + i0};
  }
};

/// Velocities of one ring's corners reduced to what d(phi)/dt needs: their mean (the far-field
/// point doublet moves with it) and each edge's mean end velocity.
struct RingMotion {
  double mean[3];
  double edge[4][3];
};

RingMotion make_ring_motion(const Eigen::MatrixXd& corner_velocity, int j) {
  RingMotion m{};
  for (int d = 0; d < 3; ++d) {
    double sum = 0.0;
    for (int c = 0; c < 4; ++c) sum += corner_velocity(j, 3 * c + d);
    m.mean[d] = 0.25 * sum;
    for (int e = 0; e < 4; ++e) {
      const int b = (e + 1) & 3;
      m.edge[e][d] = 0.5 * (corner_velocity(j, 3 * e + d) + corner_velocity(j, 3 * b + d));
    }
  }
  return m;
}

/// Adds ring k (strength mu_j, group group_j; corner motion `motion` or nullptr) to the
/// velocities and potential rates of n points (wake_on_points' law): the vectorised far-field
/// sweep (point doublet), then the regularised segments on the gathered near points. A point of
/// the ring's own group gets nothing. `dist2` and `near` are scratch of n entries.
UPANEL_KERNEL_CLONES void accumulate_wake_on_points(const PanelKernel& k, double mu_j, int group_j,
                                                    const RingMotion* motion, const WakePoints& p, int n, double* sx,
                                                    double* sy, double* sz, double* rate, double* dist2, int* near) {
  const double cx = k.c[0];
  const double cy = k.c[1];
  const double cz = k.c[2];
  const double nx = k.n[0];
  const double ny = k.n[1];
  const double nz = k.n[2];
  const double mu_a = k.area_4pi * mu_j;
  const double far2 = k.far2;
  const double ux = motion != nullptr ? motion->mean[0] : 0.0;
  const double uy = motion != nullptr ? motion->mean[1] : 0.0;
  const double uz = motion != nullptr ? motion->mean[2] : 0.0;
  const double* const px = p.px;
  const double* const py = p.py;
  const double* const pz = p.pz;
  const double* const vpx = p.vpx;
  const double* const vpy = p.vpy;
  const double* const vpz = p.vpz;
  // Each point sees the Rosenhead–Moore rings of ring_velocity with its own core (the larger of
  // the kernel's and the point's), in the far field as in the segments.
  const double* const pcore2 = p.core2;
  const int* const group = p.group;
#pragma omp simd
  for (int i = 0; i < n; ++i) {
    const double dx = px[i] - cx;
    const double dy = py[i] - cy;
    const double dz = pz[i] - cz;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const bool other = group[i] != group_j;
    const bool far = r2 > far2 && other;
    const double safe_r2 = far ? r2 + pcore2[i] : 1.0;
    const double inv_r2 = 1.0 / safe_r2;
    // Point doublet of moment mu A n, regularised as the ring is.
    const double s_mu = far ? mu_a * inv_r2 / std::sqrt(safe_r2) : 0.0;
    const double t = 3.0 * (dx * nx + dy * ny + dz * nz) * inv_r2 * s_mu;
    const double cn = (1.0 - 3.0 * pcore2[i] * inv_r2) * s_mu;
    const double vx = cn * nx - t * dx;
    const double vy = cn * ny - t * dy;
    const double vz = cn * nz - t * dz;
    sx[i] += vx;
    sy[i] += vy;
    sz[i] += vz;
    if (rate != nullptr) rate[i] -= (ux - vpx[i]) * vx + (uy - vpy[i]) * vy + (uz - vpz[i]) * vz;
    // Near points of another group go to the exact pass; the rest are done (+inf marks them).
    dist2[i] = other ? r2 : std::numeric_limits<double>::infinity();
  }
  int num_near = 0;
  for (int i = 0; i < n; ++i) {
    near[num_near] = i;
    num_near += dist2[i] <= far2 ? 1 : 0;
  }
  if (num_near == 0) return;
  alignas(64) double bx[kNearBlock];
  alignas(64) double by[kNearBlock];
  alignas(64) double bz[kNearBlock];
  alignas(64) double bc[kNearBlock];
  alignas(64) double bu[3][kNearBlock];
  alignas(64) double ox[kNearBlock];
  alignas(64) double oy[kNearBlock];
  alignas(64) double oz[kNearBlock];
  alignas(64) double orate[kNearBlock];
  double r0sq[4];
  double cut[4];
  double eu[4][3];
  for (int e = 0; e < 4; ++e) {
    r0sq[e] = k.r0[e][0] * k.r0[e][0] + k.r0[e][1] * k.r0[e][1] + k.r0[e][2] * k.r0[e][2];
    // A zero-length edge is dropped: its cut-off is +inf.
    cut[e] = r0sq[e] == 0.0 ? std::numeric_limits<double>::infinity() : k.cut2_r0sq[e];
    for (int d = 0; d < 3; ++d) eu[e][d] = motion != nullptr ? motion->edge[e][d] : 0.0;
  }
  for (int q0 = 0; q0 < num_near; q0 += kNearBlock) {
    const int nb = std::min(kNearBlock, num_near - q0);
    const int* idx = near + q0;
    for (int t = 0; t < nb; ++t) {
      const int i = idx[t];
      bx[t] = px[i];
      by[t] = py[i];
      bz[t] = pz[i];
      bc[t] = p.core2[i];
      bu[0][t] = vpx[i];
      bu[1][t] = vpy[i];
      bu[2][t] = vpz[i];
    }
#pragma omp simd
    for (int t = 0; t < nb; ++t) {
      const RingSegments g = ring_segments(k, bx[t], by[t], bz[t], bc[t]);
      double vx = 0.0;
      double vy = 0.0;
      double vz = 0.0;
      double rt = 0.0;
      for (int e = 0; e < 4; ++e) {
        // Same segment law as ring_velocity, with the larger of the two cores.
        const bool keep = g.cross2[e] > cut[e];
        const double den = g.cross2[e] + bc[t] * r0sq[e];
        const double proj = g.proj[e];
        const double f = keep ? -kInv4Pi * mu_j * proj / den : 0.0;
        const double wx = f * g.qx[e];
        const double wy = f * g.qy[e];
        const double wz = f * g.qz[e];
        vx += wx;
        vy += wy;
        vz += wz;
        rt -= (eu[e][0] - bu[0][t]) * wx + (eu[e][1] - bu[1][t]) * wy + (eu[e][2] - bu[2][t]) * wz;
      }
      ox[t] = vx;
      oy[t] = vy;
      oz[t] = vz;
      orate[t] = rt;
    }
    for (int t = 0; t < nb; ++t) {
      const int i = idx[t];
      sx[i] += ox[t];
      sy[i] += oy[t];
      sz[i] += oz[t];
    }
    if (rate != nullptr) {
      for (int t = 0; t < nb; ++t) rate[idx[t]] += orate[t];
    }
  }
}

/// potential_influence's contract: with points_are_centroids, one point per panel.
void check_collocation(int num_points, int num_panels, bool points_are_centroids) {
  if (points_are_centroids && num_points != num_panels) {
    throw std::invalid_argument("potential_influence: points_are_centroids needs one point per panel, got " +
                                std::to_string(num_points) + " points for " + std::to_string(num_panels) + " panels");
  }
}

}  // namespace

UnitPotential panel_potential(const PanelSet& panels, int j, const Eigen::Vector3d& p, const KernelOptions& options) {
  check_options(options);
  check_index(panels, j);
  const PanelKernel k = make_kernel(panels, j, options);
  return potential_at(k, p.x(), p.y(), p.z());
}

Eigen::Vector3d doublet_velocity(const PanelSet& panels, int j, const Eigen::Vector3d& p,
                                 const KernelOptions& options) {
  check_options(options);
  check_index(panels, j);
  const PanelKernel k = make_kernel(panels, j, options);
  const Vec3 v = doublet_velocity_at(k, p.x(), p.y(), p.z());
  return {v.x, v.y, v.z};
}

Eigen::Vector3d source_velocity(const PanelSet& panels, int j, const Eigen::Vector3d& p, const KernelOptions& options) {
  check_options(options);
  check_index(panels, j);
  const PanelKernel k = make_kernel(panels, j, options);
  const Vec3 v = source_velocity_at(k, p.x(), p.y(), p.z());
  return {v.x, v.y, v.z};
}

void potential_influence(const PanelSet& panels, const Eigen::MatrixX3d& points, bool points_are_centroids,
                         const KernelOptions& options, Eigen::MatrixXd& C, Eigen::MatrixXd* B) {
  check_options(options);
  const int num_points = static_cast<int>(points.rows());
  const int num_panels = panels.size();
  check_collocation(num_points, num_panels, points_are_centroids);
  C.resize(num_points, num_panels);
  if (B != nullptr) B->resize(num_points, num_panels);
  if (num_points == 0 || num_panels == 0) return;

  const std::vector<PanelKernel> kernels = make_kernels(panels, options);
  const double* px = points.col(0).data();
  const double* py = points.col(1).data();
  const double* pz = points.col(2).data();
  double* c_data = C.data();
  double* b_data = B != nullptr ? B->data() : nullptr;
  const std::size_t ld = static_cast<std::size_t>(num_points);

  // Column-major matrices: each thread fills whole columns (one panel against all points), so
  // writes are contiguous and the panel's constants stay in registers.
#pragma omp parallel default(none) \
    shared(kernels, px, py, pz, c_data, b_data, ld, num_points, num_panels, points_are_centroids)
  {
    std::vector<double> dist2(ld);
    std::vector<int> near(ld);
#pragma omp for schedule(dynamic, 8)
    for (int j = 0; j < num_panels; ++j) {
      double* cj = c_data + ld * static_cast<std::size_t>(j);
      double* bj = b_data != nullptr ? b_data + ld * static_cast<std::size_t>(j) : nullptr;
      fill_column(kernels[static_cast<std::size_t>(j)], j, px, py, pz, num_points, points_are_centroids, cj, bj,
                  dist2.data(), near.data());
    }
  }
}

void potential_influence(const PanelSet& panels, const Eigen::MatrixX3d& points, bool points_are_centroids,
                         const KernelOptions& options, Eigen::MatrixXd* C, const Eigen::VectorXd& sigma,
                         Eigen::VectorXd& b_sigma) {
  check_options(options);
  const int num_points = static_cast<int>(points.rows());
  const int num_panels = panels.size();
  check_collocation(num_points, num_panels, points_are_centroids);
  if (sigma.size() != num_panels) {
    throw std::invalid_argument("potential_influence: sigma has " + std::to_string(sigma.size()) + " entries for " +
                                std::to_string(num_panels) + " panels");
  }
  if (C != nullptr) C->resize(num_points, num_panels);
  b_sigma = Eigen::VectorXd::Zero(num_points);
  if (num_points == 0 || num_panels == 0) return;

  const std::vector<PanelKernel> kernels = make_kernels(panels, options);
  const double* px = points.col(0).data();
  const double* py = points.col(1).data();
  const double* pz = points.col(2).data();
  const std::size_t ld = static_cast<std::size_t>(num_points);
  // The source columns of one block at a time: #P x kBlock beside C instead of a second #P x #N.
  constexpr int kBlock = 128;
  const int width = std::min(kBlock, num_panels);
  Eigen::MatrixXd block(num_points, width);
  Eigen::MatrixXd c_block(num_points, C == nullptr ? width : 0);
  double* block_data = block.data();
  double* c_data = C != nullptr ? C->data() : nullptr;
  double* c_block_data = c_block.data();

#pragma omp parallel default(none) shared(kernels, px, py, pz, c_data, c_block_data, block_data, block, sigma, \
                                          b_sigma, ld, num_points, num_panels, points_are_centroids)
  {
    std::vector<double> dist2(ld);
    std::vector<int> near(ld);
    for (int j0 = 0; j0 < num_panels; j0 += kBlock) {
      const int j1 = std::min(num_panels, j0 + kBlock);
#pragma omp for schedule(dynamic, 4)
      for (int j = j0; j < j1; ++j) {
        double* cj = c_data != nullptr ? c_data + ld * static_cast<std::size_t>(j)
                                       : c_block_data + ld * static_cast<std::size_t>(j - j0);
        double* bj = block_data + ld * static_cast<std::size_t>(j - j0);
        fill_column(kernels[static_cast<std::size_t>(j)], j, px, py, pz, num_points, points_are_centroids, cj, bj,
                    dist2.data(), near.data());
      }
#pragma omp single
      b_sigma.noalias() += block.leftCols(j1 - j0) * sigma.segment(j0, j1 - j0);
    }
  }
}

Eigen::MatrixX3d induced_velocity(const PanelSet& panels, const Eigen::VectorXd& mu, const Eigen::VectorXd& sigma,
                                  const Eigen::MatrixX3d& points, const KernelOptions& options) {
  check_options(options);
  const int num_points = static_cast<int>(points.rows());
  const int num_panels = panels.size();
  if (mu.size() != num_panels) {
    throw std::invalid_argument("induced_velocity: mu has " + std::to_string(mu.size()) + " entries for " +
                                std::to_string(num_panels) + " panels");
  }
  const bool with_source = sigma.size() != 0;
  if (with_source && sigma.size() != num_panels) {
    throw std::invalid_argument("induced_velocity: sigma has " + std::to_string(sigma.size()) + " entries for " +
                                std::to_string(num_panels) + " panels (or pass it empty)");
  }
  Eigen::MatrixX3d velocity = Eigen::MatrixX3d::Zero(num_points, 3);
  if (num_points == 0 || num_panels == 0) return velocity;

  const std::vector<PanelKernel> kernels = make_kernels(panels, options);
  const double* px = points.col(0).data();
  const double* py = points.col(1).data();
  const double* pz = points.col(2).data();
  double* vx = velocity.col(0).data();
  double* vy = velocity.col(1).data();
  double* vz = velocity.col(2).data();

  // Tiles of points, each swept against every panel by one thread: panel constants stay in
  // registers, the loop over the tile's points vectorises, and every point sums its panels in
  // index order, so the result does not depend on the thread count. Tiles are small enough
  // that a few hundred points (an early wake) still feed all threads.
  constexpr int kMaxTile = 256;
  constexpr int kMinTile = 16;
  const int threads = std::max(1, omp_get_max_threads());
  const int tile = std::clamp((num_points + 4 * threads - 1) / (4 * threads), kMinTile, kMaxTile);
  const int num_tiles = (num_points + tile - 1) / tile;

#pragma omp parallel default(none) \
    shared(kernels, mu, sigma, with_source, px, py, pz, vx, vy, vz, num_points, num_panels, tile, num_tiles)
  {
    std::vector<double> dist2(static_cast<std::size_t>(tile));
    std::vector<int> near(static_cast<std::size_t>(tile));
#pragma omp for schedule(dynamic, 1)
    for (int t = 0; t < num_tiles; ++t) {
      const int i0 = t * tile;
      const int n = std::min(tile, num_points - i0);
      for (int j = 0; j < num_panels; ++j) {
        const double mu_j = mu(j);
        const double sigma_j = with_source ? sigma(j) : 0.0;
        if (mu_j == 0.0 && sigma_j == 0.0) continue;
        accumulate_velocity(kernels[static_cast<std::size_t>(j)], mu_j, sigma_j, px + i0, py + i0, pz + i0, n, vx + i0,
                            vy + i0, vz + i0, dist2.data(), near.data());
      }
    }
  }
  return velocity;
}

WakeOnPoints wake_on_points(const PanelSet& rings, const Eigen::VectorXd& mu, const Eigen::MatrixXd* corner_velocity,
                            const Eigen::MatrixX3d& points, const Eigen::MatrixX3d& point_velocity,
                            const Eigen::VectorXd& point_core, const KernelOptions& options,
                            const Eigen::VectorXi& ring_group, const Eigen::VectorXi& point_group) {
  check_options(options);
  const int num_points = static_cast<int>(points.rows());
  const int num_panels = rings.size();
  if (mu.size() != num_panels || point_velocity.rows() != num_points || point_core.size() != num_points ||
      (corner_velocity && (corner_velocity->rows() != num_panels || corner_velocity->cols() != 12)) ||
      (ring_group.size() != 0 && point_group.size() != 0 &&
       (ring_group.size() != num_panels || point_group.size() != num_points))) {
    throw std::invalid_argument("wake_on_points: array sizes do not match (" + std::to_string(num_panels) +
                                " panels, " + std::to_string(num_points) + " points)");
  }
  WakeOnPoints out;
  out.velocity = Eigen::MatrixX3d::Zero(num_points, 3);
  const bool with_rate = corner_velocity != nullptr;
  if (with_rate) out.potential_rate = Eigen::VectorXd::Zero(num_points);
  if (num_points == 0 || num_panels == 0) return out;
  const std::vector<PanelKernel> kernels = make_kernels(rings, options);
  const bool grouped = ring_group.size() != 0 && point_group.size() != 0;

  // Struct-of-arrays copies of the points: the tiles below sweep contiguous runs of them.
  std::vector<double> soa(static_cast<std::size_t>(num_points) * 7);
  WakePoints pts{};
  double* cols[7];
  for (int c = 0; c < 7; ++c) cols[c] = soa.data() + static_cast<std::size_t>(c) * static_cast<std::size_t>(num_points);
  pts.px = cols[0];
  pts.py = cols[1];
  pts.pz = cols[2];
  pts.vpx = cols[3];
  pts.vpy = cols[4];
  pts.vpz = cols[5];
  pts.core2 = cols[6];
  std::vector<int> group(static_cast<std::size_t>(num_points), std::numeric_limits<int>::min());
  for (int i = 0; i < num_points; ++i) {
    const auto u = static_cast<std::size_t>(i);
    for (int c = 0; c < 3; ++c) {
      cols[c][u] = points(i, c);
      cols[3 + c][u] = point_velocity(i, c);
    }
    const double core = std::max(options.core_radius, point_core(i));
    cols[6][u] = core * core;
    if (grouped) group[u] = point_group(i);
  }
  pts.group = group.data();
  std::vector<RingMotion> motion;
  if (with_rate) {
    motion.resize(static_cast<std::size_t>(num_panels));
    for (int j = 0; j < num_panels; ++j) motion[static_cast<std::size_t>(j)] = make_ring_motion(*corner_velocity, j);
  }

  double* sx = out.velocity.col(0).data();
  double* sy = out.velocity.col(1).data();
  double* sz = out.velocity.col(2).data();
  double* rate = with_rate ? out.potential_rate.data() : nullptr;

  // Tiles of points swept against every ring by one thread, as in induced_velocity: each point
  // sums its rings in index order, so the result does not depend on the thread count.
  constexpr int kMaxTile = 256;
  constexpr int kMinTile = 16;
  const int threads = std::max(1, omp_get_max_threads());
  const int tile = std::clamp((num_points + 4 * threads - 1) / (4 * threads), kMinTile, kMaxTile);
  const int num_tiles = (num_points + tile - 1) / tile;

#pragma omp parallel default(none) shared(kernels, mu, motion, pts, ring_group, grouped, with_rate, sx, sy, sz, rate, \
                                          num_points, num_panels, tile, num_tiles)
  {
    std::vector<double> dist2(static_cast<std::size_t>(tile));
    std::vector<int> near(static_cast<std::size_t>(tile));
#pragma omp for schedule(dynamic, 1)
    for (int t = 0; t < num_tiles; ++t) {
      const int i0 = t * tile;
      const int n = std::min(tile, num_points - i0);
      const WakePoints sub = pts.offset(i0);
      for (int j = 0; j < num_panels; ++j) {
        const double mu_j = mu(j);
        if (mu_j == 0.0) continue;
        const int group_j = grouped ? ring_group(j) : std::numeric_limits<int>::max();
        accumulate_wake_on_points(kernels[static_cast<std::size_t>(j)], mu_j, group_j,
                                  with_rate ? &motion[static_cast<std::size_t>(j)] : nullptr, sub, n, sx + i0, sy + i0,
                                  sz + i0, rate != nullptr ? rate + i0 : nullptr, dist2.data(), near.data());
      }
    }
  }
  return out;
}

}  // namespace upanel::kernels
