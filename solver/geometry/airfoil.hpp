// Airfoil sections: NACA 4- and 5-digit generators and Selig-format .dat files.
#pragma once

#include <Eigen/Core>
#include <string>

namespace upanel {

/// A closed airfoil contour in unit-chord coordinates (x from 0 at the leading edge to 1 at
/// the trailing edge, z up), ordered from the trailing edge over the upper surface to the
/// leading edge and back along the lower surface to the trailing edge. First and last points
/// coincide (sharp trailing edge; a blunt one is closed, see docs/case-format.md).
struct Airfoil {
  std::string name;
  Eigen::MatrixX2d points;  ///< #P×2 (x, z), unit chord
};

/// Spacing of chordwise or spanwise panel edges.
enum class Spacing { Uniform, Cosine };

/// NACA 4-digit ("0012", "2412") or 5-digit ("23012") section, closed trailing edge.
/// Throws InputError for an unknown designation.
[[nodiscard]] Airfoil naca_airfoil(const std::string& designation, int points_per_side = 200);

/// Reads a Selig-format file (name line, then "x z" rows TE→upper→LE→lower→TE). Lednicer
/// files (two blocks) are recognised too. Normalises to unit chord. Throws InputError with the
/// file and line for malformed content.
[[nodiscard]] Airfoil read_airfoil_file(const std::string& path);

/// A NACA designation if `ref` looks like one ("0012", "naca0012", "NACA 23012"), else the
/// path of an airfoil file. Throws InputError naming `ref` when it is neither.
[[nodiscard]] Airfoil load_airfoil(const std::string& ref);

/// True when `ref` is a NACA 4- or 5-digit designation that naca_airfoil accepts.
[[nodiscard]] bool is_naca_designation(const std::string& ref);

/// Resamples an airfoil to `panels_per_side` panels on each surface with the given spacing in
/// x (cosine clusters at LE and TE). Result has 2*panels_per_side + 1 points, TE first and last,
/// the LE point at index panels_per_side.
[[nodiscard]] Airfoil resample_airfoil(const Airfoil& airfoil, int panels_per_side, Spacing spacing);

/// Spacing fractions: n+1 values from 0 to 1.
[[nodiscard]] Eigen::VectorXd spacing_fractions(int n, Spacing spacing);

}  // namespace upanel
