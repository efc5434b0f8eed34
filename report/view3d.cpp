// Snapshots -> three.js buffers for the report's 3-D view (colours computed here, not in JS: R5).
#include "report/view3d.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/base64.hpp"
#include "common/colour_tables.hpp"
#include "report/encode.hpp"
#include "report/format.hpp"
#include "solver/snapshot/panel_samples.hpp"
#include "solver/snapshot/vtp.hpp"

namespace upanel::report {
namespace {

using Rgb = std::array<double, 3>;

/// Colours of the palette the page indexes per panel: 256 steps of the map are finer than the
/// 9 samples it is interpolated from (colour_tables.hpp).
constexpr int kPaletteSize = 256;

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

bool is_body(const snapshot::Snapshot& s, int f) { return s.kind(f) == static_cast<int>(snapshot::PanelKind::Body); }

/// The panels of one kind as their own mesh: the vertices they use, in order of first use, and
/// their faces indexed into them (4 per panel, -1 for triangles).
struct Part {
  std::vector<float> positions;
  std::vector<std::int32_t> faces;
  std::vector<int> panels;  // the snapshot's face index of each panel
};

Part part_of(const snapshot::Snapshot& s, bool body) {
  Part p;
  std::vector<std::int32_t> index(static_cast<std::size_t>(s.vertices.rows()), -1);
  for (int f = 0; f < s.num_faces(); ++f) {
    if (is_body(s, f) != body) continue;
    p.panels.push_back(f);
    for (int k = 0; k < 4; ++k) {
      const int v = s.faces(f, k);
      if (v < 0) {
        p.faces.push_back(-1);
        continue;
      }
      std::int32_t& at = index[static_cast<std::size_t>(v)];
      if (at < 0) {
        at = static_cast<std::int32_t>(p.positions.size() / 3);
        for (int c = 0; c < 3; ++c) p.positions.push_back(static_cast<float>(s.vertices(v, c)));
      }
      p.faces.push_back(at);
    }
  }
  return p;
}

/// Bytes of base64 one snapshot embeds (positions, faces, colour indices), for the budget.
std::uintmax_t embedded_bytes(const snapshot::Snapshot& s) {
  const auto faces = static_cast<std::uintmax_t>(s.num_faces());
  const auto vertices = static_cast<std::uintmax_t>(s.vertices.rows());
  return (vertices * 12 + faces * 17) * 4 / 3;
}

std::string step_label(const snapshot::Snapshot& s) {
  return "t = " + format_significant(s.time, 6) + " s (step " + std::to_string(s.step) + ")";
}

}  // namespace

std::vector<std::size_t> choose_snapshots(std::size_t count, std::size_t limit) {
  std::vector<std::size_t> chosen;
  limit = std::max<std::size_t>(1, limit);
  if (count <= limit) {
    for (std::size_t i = 0; i < count; ++i) chosen.push_back(i);
    return chosen;
  }
  if (limit == 1) return {count - 1};
  for (std::size_t i = 0; i < limit; ++i)
    chosen.push_back(static_cast<std::size_t>(
        std::llround(static_cast<double>(i) * static_cast<double>(count - 1) / static_cast<double>(limit - 1))));
  return chosen;
}

std::optional<View3D> make_view3d(const std::vector<snapshot::Snapshot>& snapshots, const View3DOptions& options,
                                  const ColourRange& cp_range, const std::string& steps_note) {
  if (snapshots.empty()) return std::nullopt;
  const snapshot::Snapshot& last = snapshots.back();
  if (last.num_faces() == 0 || last.num_faces() > options.max_panels) return std::nullopt;
  ColourRange range = cp_range;
  if (range.empty()) {
    ColourRangeSamples own;
    for (const snapshot::Snapshot& s : snapshots) add_cp_samples(own, s);
    range = own.range();
  }
  if (range.empty()) return std::nullopt;
  ColourScale scale{range.min, range.max};
  if (!(scale.hi > scale.lo)) {
    scale.lo -= 0.5;
    scale.hi += 0.5;
  }

  std::vector<unsigned char> palette;
  for (int i = 0; i < kPaletteSize; ++i)
    for (const double c : coolwarm(static_cast<double>(i) / (kPaletteSize - 1)))
      palette.push_back(static_cast<unsigned char>(std::clamp(std::lround(c), 0L, 255L)));

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  std::vector<std::vector<std::int32_t>> body_faces;  // distinct body meshes
  nlohmann::json entries = nlohmann::json::array();
  bool any_below = false, any_above = false;
  std::string caption, clip_note;
  for (const snapshot::Snapshot& s : snapshots) {
    const Part body = part_of(s, true);
    const Part wake = part_of(s, false);
    if (body.panels.empty()) continue;
    std::size_t mesh = 0;
    while (mesh < body_faces.size() && body_faces[mesh] != body.faces) ++mesh;
    if (mesh == body_faces.size()) body_faces.push_back(body.faces);
    // What the end colours stand for in this snapshot (its own panels, not the run's).
    int below = 0, above = 0;
    double lowest = range.min, highest = range.max;
    std::vector<unsigned char> colour;
    colour.reserve(body.panels.size());
    for (const int f : body.panels) {
      const double cp = s.cp(f);
      colour.push_back(static_cast<unsigned char>(
          std::clamp(std::lround(scale(cp) * (kPaletteSize - 1)), 0L, static_cast<long>(kPaletteSize - 1))));
      if (!std::isfinite(cp)) continue;
      below += cp < range.min ? 1 : 0;
      above += cp > range.max ? 1 : 0;
      lowest = std::min(lowest, cp);
      highest = std::max(highest, cp);
    }
    any_below = any_below || below > 0;
    any_above = any_above || above > 0;
    for (const int f : body.panels)
      for (int k = 0; k < 4; ++k)
        if (s.faces(f, k) >= 0) {
          lo = lo.cwiseMin(s.vertices.row(s.faces(f, k)).transpose());
          hi = hi.cwiseMax(s.vertices.row(s.faces(f, k)).transpose());
        }
    std::string note;
    if (below > 0 || above > 0) {
      const auto part = [](int count, const char* side, double end, const char* extreme, double value) {
        return std::to_string(count) + (count == 1 ? " panel " : " panels ") + side + " " + format_significant(end, 3) +
               " (" + extreme + " " + format_significant(value, 3) + ")";
      };
      if (below > 0) note = part(below, "below", range.min, "lowest", lowest);
      if (above > 0) note += (note.empty() ? "" : " and ") + part(above, "above", range.max, "highest", highest);
      note = "Beyond the colour range, drawn in its end colours: " + note + ".";
    }
    const std::string label = step_label(s);
    const std::string text = label + ": " + std::to_string(body.panels.size()) + " body panels coloured by Cp, " +
                             std::to_string(wake.panels.size()) + " wake panels.";
    entries.push_back({{"step", s.step},
                       {"time", s.time},
                       {"label", label},
                       {"caption", text},
                       {"clip_note", note},
                       {"body",
                        {{"positions", base64_of(body.positions)},
                         {"vertices", body.positions.size() / 3},
                         {"mesh", mesh},
                         {"colours", base64_of(colour)}}},
                       {"wake",
                        {{"positions", base64_of(wake.positions)},
                         {"vertices", wake.positions.size() / 3},
                         {"faces", base64_of(wake.faces)},
                         {"panels", wake.panels.size()}}}});
    caption = text;
    clip_note = note;
  }
  if (entries.empty()) return std::nullopt;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double radius = std::max(1e-9, 0.5 * (hi - lo).norm());
  nlohmann::json meshes = nlohmann::json::array();
  for (const std::vector<std::int32_t>& faces : body_faces)
    meshes.push_back({{"faces", base64_of(faces)}, {"panels", faces.size() / 4}});

  nlohmann::json j;
  j["palette"] = base64_of(palette);
  j["meshes"] = meshes;
  j["edges"] = static_cast<int>(body_faces.front().size() / 4) <= options.max_edge_panels;
  j["snapshots"] = entries;
  j["centre"] = {centre.x(), centre.y(), centre.z()};
  j["radius"] = radius;
  // Solver axes: x aft, y starboard, z up; the same iso direction as `upanel render`.
  j["iso"] = {-1.0, -1.3, 0.9};
  j["hint"] = " Drag to rotate, right-drag to pan, scroll to zoom.";

  View3D v;
  v.field_label = "Cp";
  v.data_json = inline_json(j.dump());
  v.snapshots = static_cast<int>(entries.size());
  v.step_label = entries.back()["label"].get<std::string>();
  v.steps_note = steps_note;
  v.caption = caption + j["hint"].get<std::string>();
  v.clip_note = clip_note;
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
  // A clipped end is marked when any snapshot the view steps through has panels beyond it.
  if (any_below) v.ticks.front().label = "\u2264 " + v.ticks.front().label;
  if (any_above) v.ticks.back().label = "\u2265 " + v.ticks.back().label;
  return v;
}

std::optional<View3D> make_view3d(const snapshot::Snapshot& snapshot, const View3DOptions& options,
                                  const ColourRange& cp_range) {
  return make_view3d(std::vector<snapshot::Snapshot>{snapshot}, options, cp_range);
}

std::optional<View3D> make_run_view3d(const std::vector<std::string>& files, const View3DOptions& options,
                                      std::vector<std::string>& warnings) {
  if (files.empty()) return std::nullopt;
  try {
    snapshot::Snapshot last = snapshot::read_vtp(files.back());
    if (last.num_faces() > options.max_panels) {
      warnings.push_back(files.back() + ": " + std::to_string(last.num_faces()) +
                         " panels, more than the 3-D view takes (" + std::to_string(options.max_panels) +
                         "); no 3-D view");
      return std::nullopt;
    }
    // The last snapshot is the largest (the wake only grows): the budget's measure.
    const std::uintmax_t each = std::max<std::uintmax_t>(1, embedded_bytes(last));
    const auto by_bytes = static_cast<std::size_t>(std::max<std::uintmax_t>(1, options.max_bytes / each));
    const std::size_t limit = std::min(static_cast<std::size_t>(std::max(1, options.max_snapshots)), by_bytes);
    const std::vector<std::size_t> chosen = choose_snapshots(files.size(), limit);
    // Coloured over the whole run, as the frames are: the view and the frame strip agree.
    ColourRangeSamples cp;
    std::vector<snapshot::Snapshot> shown;
    std::size_t next = 0;
    for (std::size_t i = 0; i < files.size(); ++i) {
      const bool keep = next < chosen.size() && chosen[next] == i;
      if (keep) ++next;
      if (i + 1 == files.size()) {
        add_cp_samples(cp, last);
        shown.push_back(std::move(last));
        continue;
      }
      try {
        snapshot::Snapshot s = snapshot::read_vtp(files[i]);
        add_cp_samples(cp, s);
        if (keep) shown.push_back(std::move(s));
      } catch (const std::exception& e) {
        warnings.push_back("3-D view without " + files[i] + ": " + e.what());
      }
    }
    std::string note;
    if (shown.size() < files.size()) {
      note = std::to_string(shown.size()) + " of the run's " + std::to_string(files.size()) +
             " snapshots, evenly spaced from the first to the last (the report embeds at most " +
             std::to_string(options.max_snapshots) + " snapshots and " + format_bytes(options.max_bytes) + " of them).";
    }
    std::optional<View3D> v = make_view3d(shown, options, cp.range(), note);
    if (!v) warnings.push_back(files.back() + ": no body panels to show; no 3-D view");
    return v;
  } catch (const std::exception& e) {
    warnings.push_back(std::string("no 3-D view: ") + e.what());
    return std::nullopt;
  }
}

void add_cp_samples(ColourRangeSamples& samples, const snapshot::Snapshot& s) {
  samples.add(s.step, snapshot::area_weighted(s, s.cp, snapshot::PanelKind::Body));
}

}  // namespace upanel::report
