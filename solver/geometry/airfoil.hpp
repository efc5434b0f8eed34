// Airfoil sections: NACA 4- and 5-digit generators, Selig/Lednicer .dat files, resampling.
#pragma once

#include <Eigen/Core>
#include <string>

namespace upanel::geometry {

/// A closed airfoil contour in unit-chord coordinates (x from 0 at the leading edge to 1 at
/// the trailing edge, z up), ordered from the trailing edge over the upper surface to the
/// leading edge and back along the lower surface to the trailing edge (counter-clockwise in the
/// (x, z) plane). First and last points coincide: the trailing edge is sharp. A blunt trailing
/// edge read from a file is closed by moving its two TE points to their midpoint.
/// Cambered NACA sections keep the standard definition (chord line from (0, 0) to (1, 0)), so
/// their nose reaches slightly ahead of x = 0 (x_min = -7.7e-5 for 2412, -6.5e-4 for 23012).
struct Airfoil {
  std::string name;
  Eigen::MatrixX2d points;  ///< #P×2 (x, z), unit chord
};

/// Spacing of chordwise or spanwise panel edges.
enum class Spacing { Uniform, Cosine };

/// NACA 4-digit ("0012", "2412") or 5-digit ("23012"; reflexed "23112") section with the
/// closed-trailing-edge thickness law (last coefficient -0.1036). 5-digit LPQXX: design lift
/// 0.15 L, camber-line constants m, k1 (and k2/k1 for Q = 1) of Abbott & von Doenhoff §6.6,
/// k1 scaled by L/2; P = 1..5 standard, 2..5 reflexed. `designation` as is_naca_designation.
/// Result: 2*points_per_side + 1 points (cosine-spaced chordwise parameter), TE (1, 0) first
/// and last, the LE (0, 0) at index points_per_side; upper row n-i and lower row n+i share the
/// parameter x_i, so their mean is the camber line point (x_i, z_c(x_i)). name "NACA 2412".
/// Throws InputError for an unknown designation or points_per_side < 4.
[[nodiscard]] Airfoil naca_airfoil(const std::string& designation, int points_per_side = 200);

/// Reads a Selig-format file (name line, then "x z" rows TE→upper→LE→lower→TE). Lednicer
/// files (name line, a count line "NU. NL.", the upper then the lower surface, each LE→TE)
/// are recognised by the count line. Blank lines and '#' comment lines are skipped; values may
/// be separated by spaces, tabs or commas; a file without a name line is named after its stem.
/// Processing: a blunt TE is closed by moving both TE points to their midpoint; the point of
/// smallest x is the LE; the contour is translated, rotated and scaled so the LE is (0, 0) and
/// the TE (1, 0); a contour listing the lower surface first is reversed.
/// Throws InputError (file, line, what was found and expected) for: an unreadable file, a row
/// that is not exactly two numbers, a non-finite value, fewer than 10 points, a Lednicer count
/// line that does not match the rows, first and last rows not both at the TE, the smallest x
/// at an end of the contour, a self-intersecting contour, a contour taller than its chord or
/// enclosing no area.
[[nodiscard]] Airfoil read_airfoil_file(const std::string& path);

/// A NACA designation if `ref` is one ("0012", "naca0012", "NACA 23012"; see
/// is_naca_designation; generated with the default points_per_side), else the path of an
/// airfoil file (read_airfoil_file; relative paths are relative to the working directory, so
/// callers resolve them first). Throws InputError with file = `ref` when it is neither.
[[nodiscard]] Airfoil load_airfoil(const std::string& ref);

/// True when `ref` is a NACA 4- or 5-digit designation that naca_airfoil accepts:
/// case-insensitive, optional "NACA" prefix followed by optional spaces, '-' or '_', then 4 or
/// 5 digits (thickness digits not 00; 4-digit: camber position > 0 when cambered; 5-digit:
/// L >= 1, P 1..5 with Q = 0 or P 2..5 with Q = 1).
[[nodiscard]] bool is_naca_designation(const std::string& ref);

/// Resamples an airfoil to `panels_per_side` panels on each surface with the given spacing in
/// x (cosine clusters at LE and TE). Result has 2*panels_per_side + 1 points, TE first and last,
/// the LE point at index panels_per_side. A natural cubic spline in chord length runs through
/// the whole contour (its free ends at the TE corner, so the nose is interior); the LE is the
/// spline's point of smallest x (a data point when they agree to 1e-12), and point i of either
/// surface sits at x = x_le + f_i (x_te - x_le), f = spacing_fractions(panels_per_side, spacing).
/// Throws InputError for panels_per_side < 1 or fewer than 5 contour points.
[[nodiscard]] Airfoil resample_airfoil(const Airfoil& airfoil, int panels_per_side, Spacing spacing);

/// Spacing fractions: n+1 values from exactly 0 to exactly 1; Uniform i/n, Cosine
/// (1 - cos(pi i/n))/2. Throws InputError for n < 1.
[[nodiscard]] Eigen::VectorXd spacing_fractions(int n, Spacing spacing);

}  // namespace upanel::geometry
