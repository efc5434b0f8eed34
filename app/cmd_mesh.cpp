// `upanel mesh`: import and check a surface, optionally remesh it, write it, print its quality.
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "common/errors.hpp"
#include "solver/surface/surface.hpp"

namespace upanel::app {

namespace {

[[noreturn]] void bad_flag(const std::string& flag, const std::string& message) {
  InputProblem p;
  p.field = flag;
  p.message = message;
  throw InputError(std::move(p));
}

/// Parses "xmin,ymin,zmin,xmax,ymax,zmax:factor".
surface::RefineBox parse_refine(const std::string& text) {
  const std::string expected = "expected XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX:FACTOR with XMIN <= XMAX etc. and FACTOR > 0";
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos) bad_flag("--refine", "'" + text + "': missing ':FACTOR'; " + expected);
  std::vector<double> values;
  std::stringstream corners(text.substr(0, colon));
  std::string item;
  while (std::getline(corners, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(v))
      bad_flag("--refine", "'" + text + "': '" + item + "' is not a number; " + expected);
    values.push_back(v);
  }
  if (values.size() != 6)
    bad_flag("--refine", "'" + text + "': " + std::to_string(values.size()) + " corner coordinates; " + expected);
  surface::RefineBox box;
  box.lo = Eigen::Vector3d(values[0], values[1], values[2]);
  box.hi = Eigen::Vector3d(values[3], values[4], values[5]);
  const std::string f = text.substr(colon + 1);
  std::size_t used = 0;
  try {
    box.factor = std::stod(f, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != f.size() || !(box.factor > 0.0) || !std::isfinite(box.factor))
    bad_flag("--refine", "'" + text + "': factor '" + f + "'; " + expected);
  if (!(box.lo.array() <= box.hi.array()).all())
    bad_flag("--refine", "'" + text + "': a min corner exceeds the max corner; " + expected);
  return box;
}

void print_quality(const char* label, const surface::MeshQuality& q) {
  std::printf("%s: %d panels, %d vertices\n", label, q.panels, q.vertices);
  std::printf("  area %.6g m^2, volume %.6g m^3, mean edge %.4g m\n", q.area, q.volume, q.mean_edge);
  std::printf("  area ratio (max/min) %.4g, max aspect ratio %.4g, min angle %.2f deg\n", q.area_ratio,
              q.max_aspect_ratio, q.min_angle_deg);
}

std::string lower_extension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

ExitCode cmd_mesh(const MeshCliOptions& options) {
  // Every flag is checked before the (possibly slow) import and remeshing.
  const std::string out_ext = lower_extension(options.output);
  if (out_ext != ".obj" && out_ext != ".vtp")
    bad_flag("output", "'" + options.output + "': unknown format '" + out_ext + "', expected a .obj or .vtp file");
  if (options.target_panels < 0)
    bad_flag("--target-panels", std::to_string(options.target_panels) + ": expected a panel count > 0");
  if (options.edge < 0.0 || !std::isfinite(options.edge))
    bad_flag("--edge", std::to_string(options.edge) + ": expected an edge length > 0 [m]");
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    bad_flag("--scale", std::to_string(options.scale) + ": expected a factor > 0");
  if (!(options.feature_angle > 0.0 && options.feature_angle < 180.0))
    bad_flag("--feature-angle", std::to_string(options.feature_angle) + ": expected an angle in (0, 180) deg");
  const bool remesh = options.target_panels > 0 || options.edge > 0.0;
  if (!options.refine.empty() && !remesh)
    bad_flag("--refine", "needs --target-panels N or --edge L (refinement happens while remeshing)");
  surface::RemeshOptions ro;
  ro.target_panels = options.target_panels;
  ro.target_edge = options.edge;
  ro.feature_angle_deg = options.feature_angle;
  ro.preserve_volume = options.preserve_volume;
  for (const std::string& r : options.refine) ro.refine.push_back(parse_refine(r));

  surface::SurfaceImportOptions io;
  io.scale = options.scale;
  io.fix_orientation = !options.no_fix_orientation;
  std::vector<std::string> notes;
  const auto t0 = std::chrono::steady_clock::now();
  geometry::PanelMesh mesh = surface::import_surface(options.input, io, &notes);
  for (const std::string& n : notes) std::printf("note: %s\n", n.c_str());
  std::printf("%s: closed, manifold, outward, no self-intersections\n", options.input.c_str());
  print_quality("input", surface::mesh_quality(mesh));
  if (remesh) {
    mesh = surface::remesh_surface(mesh, ro);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("remeshed in %.2f s\n", s);
    print_quality("output", surface::mesh_quality(mesh));
  }
  surface::write_surface(mesh, options.output);
  std::printf("wrote %s\n", options.output.c_str());
  return ExitCode::Ok;
}

}  // namespace upanel::app
