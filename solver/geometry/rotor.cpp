// Rotor blades from a few rotor parameters (radius, cut-out, chord law, linear twist, collective).
#include "solver/geometry/rotor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "common/errors.hpp"
#include "common/text.hpp"

namespace upanel::geometry {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
/// Section pitch must stay inside (-kMaxPitchDeg, kMaxPitchDeg) [deg], as wing twist does.
constexpr double kMaxPitchDeg = 90.0;

void validate(const RotorSpec& s, std::vector<InputProblem>& problems) {
  auto add = [&](const std::string& field, const std::string& message) {
    InputProblem p;
    p.field = field;
    p.message = message;
    problems.push_back(p);
  };
  if (s.blades < 1) add("blades", "got " + std::to_string(s.blades) + ", expected an integer >= 1");
  if (!(std::isfinite(s.radius) && s.radius > 0.0)) add("radius", "got " + format_sig(s.radius) + ", expected > 0 [m]");
  if (!(std::isfinite(s.root_cutout) && s.root_cutout > 0.0 && s.root_cutout < 1.0))
    add("root_cutout", "got " + format_sig(s.root_cutout) + ", expected in (0, 1) (a fraction of the radius)");
  if (s.chord.empty()) add("chord", "got no chord, expected a chord or chord stations");
  for (std::size_t i = 0; i < s.chord.size(); ++i) {
    const RotorChordStation& c = s.chord[i];
    const std::string f = "chord[" + std::to_string(i) + "]";
    if (!(std::isfinite(c.chord) && c.chord > 0.0))
      add(f + ".chord", "got " + format_sig(c.chord) + ", expected > 0 [m]");
    if (!(std::isfinite(c.r_over_r) && c.r_over_r >= 0.0 && c.r_over_r <= 1.0))
      add(f + ".r", "got " + format_sig(c.r_over_r) + ", expected r/R in [0, 1]");
    if (i > 0 && !(c.r_over_r > s.chord[i - 1].r_over_r))
      add(f + ".r", "got " + format_sig(c.r_over_r) + " after " + format_sig(s.chord[i - 1].r_over_r) +
                        ", expected strictly increasing r/R");
  }
  if (s.chord.size() > 1) {
    if (s.chord.front().r_over_r > s.root_cutout)
      add("chord[0].r", "got " + format_sig(s.chord.front().r_over_r) + ", expected <= root_cutout = " +
                            format_sig(s.root_cutout) + " (the chord law must cover the whole blade)");
    if (s.chord.back().r_over_r != 1.0)
      add("chord[" + std::to_string(s.chord.size() - 1) + "].r",
          "got " + format_sig(s.chord.back().r_over_r) + ", expected 1 (the chord law must reach the tip)");
  }
  for (const auto& [what, v] : {std::pair{"twist_deg", s.twist_deg}, std::pair{"collective_deg", s.collective_deg},
                                std::pair{"azimuth_deg", s.azimuth_deg}})
    if (!std::isfinite(v)) add(what, "got " + format_sig(v) + ", expected a finite number [deg]");
  if (s.chordwise_panels < 2)
    add("chordwise_panels", "got " + std::to_string(s.chordwise_panels) + ", expected an integer >= 2");
  if (s.spanwise_panels < 1)
    add("spanwise_panels", "got " + std::to_string(s.spanwise_panels) + ", expected an integer >= 1");
  if (!problems.empty()) return;

  const double r_root = s.root_cutout * s.radius;
  for (const auto& [where, r] : {std::pair{"root", r_root}, std::pair{"tip", s.radius}}) {
    const double theta = rotor_pitch_deg(s, r);
    if (std::abs(theta) >= kMaxPitchDeg)
      add("twist_deg", std::string("the pitch at the ") + where + " is " + format_sig(theta) +
                           " deg, expected in (-90, 90) (collective_deg " + format_sig(s.collective_deg) +
                           ", twist_deg " + format_sig(s.twist_deg) + ")");
  }
  // Neighbouring blades must not intersect near the hub: in the rotor plane a section at r
  // spans the angles atan(c/4 / r) ahead of and atan(3c/4 / r) behind its blade axis, and the
  // two must fit in the 360/N between blades (planform bound: ignores the pitch, which only
  // shortens the projected chord).
  if (s.blades >= 2) {
    std::vector<double> radii = {r_root};
    for (const RotorChordStation& c : s.chord)
      if (c.r_over_r * s.radius > r_root) radii.push_back(c.r_over_r * s.radius);
    for (double r : radii) {
      const double c = rotor_chord(s, r);
      const double extent = std::atan(0.25 * c / r) + std::atan(0.75 * c / r);
      if (extent >= 2.0 * std::numbers::pi / s.blades) {
        add("root_cutout", "got " + format_sig(s.root_cutout) + ": neighbouring blades overlap at r = " +
                               format_sig(r) + " m (chord " + format_sig(c) + " m spans " + format_sig(extent / kDeg) +
                               " deg of azimuth, " + std::to_string(s.blades) + " blades leave " +
                               format_sig(360.0 / s.blades) + "); expected a larger root_cutout or a smaller chord");
        break;
      }
    }
  }
}

}  // namespace

double rotor_chord(const RotorSpec& spec, double r) {
  if (spec.chord.empty()) return 0.0;
  if (spec.chord.size() == 1) return spec.chord.front().chord;
  const double x = r / spec.radius;
  if (x <= spec.chord.front().r_over_r) return spec.chord.front().chord;
  for (std::size_t i = 1; i < spec.chord.size(); ++i) {
    const RotorChordStation& a = spec.chord[i - 1];
    const RotorChordStation& b = spec.chord[i];
    if (x <= b.r_over_r) return a.chord + (b.chord - a.chord) * (x - a.r_over_r) / (b.r_over_r - a.r_over_r);
  }
  return spec.chord.back().chord;
}

double rotor_pitch_deg(const RotorSpec& spec, double r) {
  const double r_root = spec.root_cutout * spec.radius;
  return spec.collective_deg + spec.twist_deg * (0.75 * spec.radius - r) / (spec.radius - r_root);
}

double rotor_blade_area(const RotorSpec& spec) {
  const double r_root = spec.root_cutout * spec.radius;
  std::vector<double> radii = {r_root};
  for (const RotorChordStation& c : spec.chord)
    if (c.r_over_r * spec.radius > r_root && c.r_over_r < 1.0) radii.push_back(c.r_over_r * spec.radius);
  radii.push_back(spec.radius);
  double area = 0.0;
  for (std::size_t i = 1; i < radii.size(); ++i)
    area += 0.5 * (rotor_chord(spec, radii[i - 1]) + rotor_chord(spec, radii[i])) * (radii[i] - radii[i - 1]);
  return spec.blades * area;
}

std::vector<RotorBlade> make_rotor_blades(const RotorSpec& spec, const std::string& name_prefix) {
  std::vector<InputProblem> problems;
  validate(spec, problems);
  if (!problems.empty()) throw InputError(problems);

  const double r_root = spec.root_cutout * spec.radius;
  std::vector<double> radii = {r_root};
  for (const RotorChordStation& c : spec.chord)
    if (c.r_over_r * spec.radius > r_root && c.r_over_r < 1.0) radii.push_back(c.r_over_r * spec.radius);
  radii.push_back(spec.radius);

  const bool cw = spec.direction == RotorSpec::Direction::Cw;
  WingSpec wing;
  wing.mirror = false;
  wing.planform = Planform::Stations;
  wing.chordwise_panels = spec.chordwise_panels;
  wing.chordwise_spacing = spec.chordwise_spacing;
  wing.spanwise_panels = spec.spanwise_panels;
  wing.spanwise_spacing = spec.spanwise_spacing;
  wing.close_tips = true;
  for (double r : radii) {
    WingStation s;
    s.chord = rotor_chord(spec, r);
    s.twist_deg = rotor_pitch_deg(spec, r);
    s.x_le = -0.25 * s.chord;  // pitch axis on the quarter chord
    s.z_le = 0.0;
    s.airfoil = spec.airfoil;
    // Cw: the mirror image (y -> -y) of a Ccw blade; sections keep x and z, so the leading edge
    // still faces -x and pitch is still nose up. Stations must increase in y: tip first.
    s.y = cw ? -r : r;
    wing.stations.push_back(s);
  }
  if (cw) std::reverse(wing.stations.begin(), wing.stations.end());

  std::vector<RotorBlade> blades;
  for (int k = 0; k < spec.blades; ++k) {
    RotorBlade b;
    b.name = name_prefix + "blade" + std::to_string(k + 1);
    b.wing = wing;
    b.wing.name = b.name;
    const double azimuth = spec.azimuth_deg + 360.0 * k / spec.blades;
    // Cw: 180 deg brings the mirrored blade (along -y, leading edge -x) to +y with its leading
    // edge at +x, the direction a clockwise blade at +y moves in.
    b.yaw_deg = cw ? 180.0 - azimuth : azimuth;
    blades.push_back(std::move(b));
  }
  return blades;
}

}  // namespace upanel::geometry
