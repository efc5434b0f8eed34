// The words of the case file, one table per enum: reading, the resolved echo and the docs test
// (tests/unit/case_file: every word is in docs/case-format.md) all use these tables.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solver/geometry/revolution.hpp"
#include "solver/geometry/rotor.hpp"
#include "solver/geometry/wing.hpp"
#include "solver/simulation_input.hpp"

namespace upanel::case_file {

template <class E>
struct Word {
  std::string_view word;
  E value;
};
template <class E, std::size_t N>
using Words = std::array<Word<E>, N>;

template <class E, std::size_t N>
[[nodiscard]] constexpr std::string_view word_of(const Words<E, N>& words, E value) {
  for (const Word<E>& w : words)
    if (w.value == value) return w.word;
  return {};
}

template <class E, std::size_t N>
[[nodiscard]] constexpr std::optional<E> value_of(const Words<E, N>& words, std::string_view word) {
  for (const Word<E>& w : words)
    if (w.word == word) return w.value;
  return std::nullopt;
}

template <class E, std::size_t N>
[[nodiscard]] std::vector<std::string> word_list(const Words<E, N>& words) {
  std::vector<std::string> out;
  for (const Word<E>& w : words) out.emplace_back(w.word);
  return out;
}

/// geometry.type: what a component is built from.
enum class GeometryType { Wing, Sphere, Ellipsoid, Fuselage, Revolution, Rotor, Mesh };
inline constexpr Words<GeometryType, 7> kGeometryTypes{{{"wing", GeometryType::Wing},
                                                        {"sphere", GeometryType::Sphere},
                                                        {"ellipsoid", GeometryType::Ellipsoid},
                                                        {"fuselage", GeometryType::Fuselage},
                                                        {"revolution", GeometryType::Revolution},
                                                        {"rotor", GeometryType::Rotor},
                                                        {"mesh", GeometryType::Mesh}}};

inline constexpr Words<geometry::Spacing, 2> kSpacings{
    {{"cosine", geometry::Spacing::Cosine}, {"uniform", geometry::Spacing::Uniform}}};

inline constexpr Words<geometry::Planform, 2> kPlanforms{
    {{"linear", geometry::Planform::Stations}, {"elliptic", geometry::Planform::Elliptic}}};

inline constexpr Words<geometry::RotorSpec::Direction, 2> kRotorDirections{
    {{"ccw", geometry::RotorSpec::Direction::Ccw}, {"cw", geometry::RotorSpec::Direction::Cw}}};

inline constexpr Words<solver::ReferenceValues::VrefMode, 2> kVelocityModes{
    {{"body", solver::ReferenceValues::VrefMode::Body}, {"local", solver::ReferenceValues::VrefMode::Local}}};

inline constexpr Words<solver::Oscillation::Kind, 2> kOscillationKinds{
    {{"heave", solver::Oscillation::Kind::Heave}, {"pitch", solver::Oscillation::Kind::Pitch}}};

inline constexpr Words<solver::TimeSpec::Start, 2> kTimeStarts{
    {{"impulsive", solver::TimeSpec::Start::Impulsive}, {"steady", solver::TimeSpec::Start::Steady}}};

inline constexpr Words<solver::WakeOptions::Rollup, 2> kRollups{
    {{"free", solver::WakeOptions::Rollup::Free}, {"frozen", solver::WakeOptions::Rollup::Frozen}}};

inline constexpr Words<solver::WakeOptions::Core, 2> kCores{
    {{"cutoff", solver::WakeOptions::Core::Cutoff}, {"smooth", solver::WakeOptions::Core::Smooth}}};

inline constexpr Words<solver::WakeOptions::BodyInfluence, 2> kBodyInfluences{
    {{"velocity", solver::WakeOptions::BodyInfluence::Velocity},
     {"potential", solver::WakeOptions::BodyInfluence::Potential}}};

inline constexpr Words<solver::WakeOptions::Summation, 3> kSummations{
    {{"auto", solver::WakeOptions::Summation::Auto},
     {"direct", solver::WakeOptions::Summation::Direct},
     {"treecode", solver::WakeOptions::Summation::Treecode}}};

inline constexpr Words<solver::SolverOptions::Linear, 3> kLinearSolvers{
    {{"auto", solver::SolverOptions::Linear::Auto},
     {"dense", solver::SolverOptions::Linear::Dense},
     {"rebuild", solver::SolverOptions::Linear::Rebuild}}};

/// validation[].normalise: divide the measured curve by the steady value of its column or not.
inline constexpr Words<bool, 2> kNormalise{{{"none", false}, {"steady", true}}};

}  // namespace upanel::case_file
