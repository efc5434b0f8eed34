// Snapshot -> three.js buffers for the report's 3-D view (colours computed here, not in JS: R5).
#include "report/view3d.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/base64.hpp"
#include "common/colour_tables.hpp"
#include "report/encode.hpp"
#include "report/format.hpp"
#include "solver/snapshot/panel_samples.hpp"

namespace upanel::report {
namespace {

using Rgb = std::array<double, 3>;

Rgb coolwarm(double t) {
  if (!std::isfinite(t)) t = 0.5;
  t = std::clamp(t, 0.0, 1.0) * 8.0;
  const int i = std::min(7, static_cast<int>(std::floor(t)));
  const double f = t - i;
  Rgb c{};
  for (int k = 0; k < 3; ++k)
    c[k] = (1.0 - f) * static_cast<double>(kCoolwarm[i][k]) + f * static_cast<double>(kCoolwarm[i + 1][k]);
  return c;
}

/// Value -> [0, 1]: two slopes with 0 at 0.5 when lo < 0 < hi, else linear.
struct ColourScale {
  double lo = 0.0;
  double hi = 1.0;
  [[nodiscard]] bool diverging() const { return lo < 0.0 && hi > 0.0; }
  [[nodiscard]] double operator()(double v) const {
    if (diverging()) return v < 0.0 ? 0.5 - 0.5 * v / lo : 0.5 + 0.5 * v / hi;
    return hi > lo ? (v - lo) / (hi - lo) : 0.5;
  }
};

template <typename T>
std::string base64_of(const std::vector<T>& values) {
  std::string bytes(values.size() * sizeof(T), '\0');
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());  // x86/ARM: little-endian
  return base64(bytes);
}

std::string hex(const Rgb& c) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s = "#";
  for (const double v : c) {
    const int b = std::clamp(static_cast<int>(std::lround(v)), 0, 255);
    s += kDigits[b >> 4];
    s += kDigits[b & 15];
  }
  return s;
}

}  // namespace

std::optional<View3D> make_view3d(const snapshot::Snapshot& s, const View3DOptions& options,
                                  const ColourRange& cp_range) {
  const int faces = s.num_faces();
  if (faces == 0 || faces > options.max_panels) return std::nullopt;
  ColourRange range = cp_range;
  if (range.empty()) {
    ColourRangeSamples own;
    add_cp_samples(own, s);
    range = own.range();
  }
  if (range.empty()) return std::nullopt;
  ColourScale scale{range.min, range.max};
  if (!(scale.hi > scale.lo)) {
    scale.lo -= 0.5;
    scale.hi += 0.5;
  }
  // What the end colours stand for in this snapshot (its own panels, not the run's).
  int below = 0;
  int above = 0;
  double lowest = range.min;
  double highest = range.max;
  for (int f = 0; f < faces; ++f) {
    if (s.kind(f) != static_cast<int>(snapshot::PanelKind::Body) || !std::isfinite(s.cp(f))) continue;
    if (s.cp(f) < range.min) ++below;
    if (s.cp(f) > range.max) ++above;
    lowest = std::min(lowest, s.cp(f));
    highest = std::max(highest, s.cp(f));
  }

  std::vector<float> body, edges, wake;
  std::vector<unsigned char> colours;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  const bool with_edges = faces <= options.max_edge_panels;
  const auto push = [&](std::vector<float>& out, int v) {
    for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(s.vertices(v, k)));
  };
  for (int f = 0; f < faces; ++f) {
    const int n = s.faces(f, 3) < 0 ? 3 : 4;
    const bool is_body = s.kind(f) == static_cast<int>(snapshot::PanelKind::Body);
    std::vector<float>& out = is_body ? body : wake;
    const std::array<int, 6> tri{0, 1, 2, 0, 2, 3};
    for (int t = 0; t < (n == 4 ? 6 : 3); ++t) push(out, s.faces(f, tri[static_cast<std::size_t>(t)]));
    if (!is_body) continue;
    const Rgb c = coolwarm(scale(s.cp(f)));
    for (int t = 0; t < (n == 4 ? 6 : 3); ++t)
      for (int k = 0; k < 3; ++k)
        colours.push_back(static_cast<unsigned char>(std::clamp(std::lround(c[k]), 0L, 255L)));
    for (int i = 0; i < n; ++i) {
      const int v = s.faces(f, i);
      lo = lo.cwiseMin(s.vertices.row(v).transpose());
      hi = hi.cwiseMax(s.vertices.row(v).transpose());
      if (with_edges) {
        push(edges, v);
        push(edges, s.faces(f, (i + 1) % n));
      }
    }
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double radius = std::max(1e-9, 0.5 * (hi - lo).norm());

  nlohmann::json j;
  j["body"] = {{"positions", base64_of(body)}, {"colours", base64_of(colours)}, {"vertices", body.size() / 3}};
  j["edges"] = {{"positions", base64_of(edges)}, {"vertices", edges.size() / 3}};
  j["wake"] = {{"positions", base64_of(wake)}, {"vertices", wake.size() / 3}};
  j["centre"] = {centre.x(), centre.y(), centre.z()};
  j["radius"] = radius;
  // Solver axes: x aft, y starboard, z up; the same iso direction as `upanel render`.
  j["iso"] = {-1.0, -1.3, 0.9};

  View3D v;
  v.field_label = "Cp";
  v.data_json = inline_json(j.dump());
  std::string gradient = "linear-gradient(to right";
  for (int i = 0; i <= 8; ++i) gradient += ", " + hex(coolwarm(i / 8.0)) + " " + format_css_percent(i / 8.0);
  v.gradient = gradient + ")";
  std::vector<double> tick_values{scale.lo, scale.hi};
  if (scale.diverging()) {
    tick_values = {scale.lo, 0.5 * scale.lo, 0.0, 0.5 * scale.hi, scale.hi};
  } else {
    tick_values = {scale.lo, 0.5 * (scale.lo + scale.hi), scale.hi};
  }
  for (const double t : tick_values) v.ticks.push_back({format_significant(t, 3), format_css_percent(scale(t))});
  if (below > 0 || above > 0) {
    const auto part = [](int count, const char* side, double end, const char* extreme, double value) {
      return std::to_string(count) + (count == 1 ? " panel " : " panels ") + side + " " + format_significant(end, 3) +
             " (" + extreme + " " + format_significant(value, 3) + ")";
    };
    std::string note;
    if (below > 0) note = part(below, "below", range.min, "lowest", lowest);
    if (above > 0) note += (note.empty() ? "" : " and ") + part(above, "above", range.max, "highest", highest);
    v.clip_note = "Beyond the colour range, drawn in its end colours: " + note + ".";
    if (below > 0) v.ticks.front().label = "\u2264 " + v.ticks.front().label;
    if (above > 0) v.ticks.back().label = "\u2265 " + v.ticks.back().label;
  }
  int body_panels = 0;
  for (int f = 0; f < faces; ++f) body_panels += s.kind(f) == static_cast<int>(snapshot::PanelKind::Body) ? 1 : 0;
  v.caption = "t = " + format_significant(s.time, 6) + " s (step " + std::to_string(s.step) +
              "): " + std::to_string(body_panels) + " body panels coloured by Cp, " +
              std::to_string(faces - body_panels) + " wake panels. Drag to rotate, right-drag to pan, scroll to zoom.";
  return v;
}

void add_cp_samples(ColourRangeSamples& samples, const snapshot::Snapshot& s) {
  samples.add(s.step, snapshot::area_weighted(s, s.cp, snapshot::PanelKind::Body));
}

}  // namespace upanel::report
